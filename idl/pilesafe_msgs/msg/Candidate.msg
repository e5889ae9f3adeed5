# One object the arm may remove.
string id
float64 expected_cost
float64 p_safe
string[] would_move
