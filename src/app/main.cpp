#include "app/cli.h"

// Large allocations get transparent huge pages through core/huge_pages, linked in with the
// library; nothing here restarts the process or changes its environment.
int main(int argc, char** argv) { return lanes::RunLanes(argc, argv); }
