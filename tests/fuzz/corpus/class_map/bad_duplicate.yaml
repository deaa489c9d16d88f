0: sand
0: rock
