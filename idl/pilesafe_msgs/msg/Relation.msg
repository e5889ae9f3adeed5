# ACT(a, b): a acts on b; SUPP(a, b): a supports b.
string a
string b
float64 probability
bool direct
