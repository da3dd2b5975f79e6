// Placeholder entry point of the awefarm CLI; the commands are added in apps/awefarm/*.cpp.
#include <cstdio>
int main() { std::puts("awefarm"); return 0; }
