#include "app/cli.h"

int main(int argc, char** argv) { return lanes::RunLanes(argc, argv); }
