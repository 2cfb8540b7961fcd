#include <iostream>
int main() { std::cout << "reachcast\n"; }
