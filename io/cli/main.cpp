#include <cstdio>
int main() { std::puts("ballast"); return 0; }
