# Remove `remove` while a second arm holds `hold`: nothing else is expected to move.
string remove
string hold
