#include <iostream>
int main() { std::cout << "reefmap\n"; }
