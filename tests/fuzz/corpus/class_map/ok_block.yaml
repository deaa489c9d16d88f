0: sand
7: sand
9: rock
