{0: lava}
