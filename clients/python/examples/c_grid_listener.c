/* The C API without Python: prints size and occupied/free/unknown counts of
 * the next grids on rt/obstacles/grid.
 *
 *   xhmap-listener-c-example [COUNT]   (domain from ROS_DOMAIN_ID)
 */
#include <stdio.h>
#include <stdlib.h>

#include "clients/python/native/xhmap_listener.h"

int main(int argc, char** argv) {
  const int count = argc > 1 ? atoi(argv[1]) : 1;
  char error[512];
  xhmap_listener* grid =
      xhmap_listener_create(XHMAP_LISTENER_GRID, -1, NULL, NULL, NULL, error, sizeof error);
  if (grid == NULL) {
    fprintf(stderr, "xhmap-listener-c-example: %s\n", error);
    return 4;
  }
  int received = 0;
  while (received < count) {
    const xhmap_listener_grid* g = NULL;
    const int32_t result = xhmap_listener_take_grid(grid, 10000, &g);
    if (result == XHMAP_LISTENER_TIMEOUT) break;
    if (result != XHMAP_LISTENER_OK) {
      fprintf(stderr, "xhmap-listener-c-example: take failed (%d)\n", (int)result);
      break;
    }
    unsigned occupied = 0, free_cells = 0, unknown = 0;
    uint32_t i;
    for (i = 0; i < g->data_size; ++i) {
      if (g->data[i] < 0) {
        ++unknown;
      } else if (g->data[i] == 0) {
        ++free_cells;
      } else {
        ++occupied;
      }
    }
    printf("grid %d.%09u %ux%u occupied=%u free=%u unknown=%u\n", (int)g->header.stamp.sec,
           (unsigned)g->header.stamp.nanosec, (unsigned)g->width, (unsigned)g->height, occupied,
           free_cells, unknown);
    ++received;
  }
  xhmap_listener_destroy(grid);
  return received == count ? 0 : 3;
}
