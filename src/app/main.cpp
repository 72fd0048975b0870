// The `runout` command line (being written).
int main() { return 0; }
