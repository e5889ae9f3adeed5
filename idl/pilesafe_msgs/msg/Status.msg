# Why a stage produced, or refused to produce, its output.
uint8 OK=0
uint8 NO_SAFE_OBJECT=1
uint8 STALE_INPUT=2
uint8 INCONSISTENT_INPUT=3
uint8 INVALID_INPUT=4
uint8 INTERNAL_ERROR=5
uint8 code
string reason
