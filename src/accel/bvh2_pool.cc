#include "accel/bvh2_pool_internal.h"

#include <oneapi/tbb/task_group.h>

namespace lanes::sah_detail {

// Copies the pool into a dense depth-first array: task-level nodes are followed through
// their links, and each serial block (already depth-first) is copied whole with its offsets
// renumbered.
void Compact(const Bvh2Node* pool, const tbb::concurrent_vector<TaskLink>& links, Bvh2Node* dense,
             uint32_t slot, uint32_t dst, uint32_t subtree_nodes) {
  while (true) {
    Bvh2Node node = pool[slot];
    if (node.count != kInteriorFlag) {
      MoveBlock(pool + slot, subtree_nodes, dst - slot, dense + dst);
      return;
    }
    const TaskLink link = links[node.offset];
    const uint32_t right_dst = dst + 1 + link.left_nodes;
    const uint32_t right_nodes = subtree_nodes - 1 - link.left_nodes;
    node.offset = right_dst;
    node.count = 0;
    dense[dst] = node;
    if (subtree_nodes > kCompactTaskNodes) {
      tbb::task_group group;
      group.run([=, &links] { Compact(pool, links, dense, link.left_slot, dst + 1, link.left_nodes); });
      Compact(pool, links, dense, link.right_slot, right_dst, right_nodes);
      group.wait();
      return;
    }
    Compact(pool, links, dense, link.left_slot, dst + 1, link.left_nodes);
    slot = link.right_slot;
    dst = right_dst;
    subtree_nodes = right_nodes;
  }
}

}  // namespace lanes::sah_detail
