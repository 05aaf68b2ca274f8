#include "app/cli.h"
#include "core/malloc_huge_pages.h"

int main(int argc, char** argv) {
  lanes::ReexecWithHugePageMalloc(argv);
  return lanes::RunLanes(argc, argv);
}
