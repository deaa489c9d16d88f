{0: sand, 1: rock, 2: coral, 255: ignore}
