// One-line summaries of decoded ROS 2 messages, which the tests compare with
// what xhmap_service_probe received (tests/support/xhmap_testing/grid_records.py):
// used by read_mcap.mjs and by the xhmap-foxglove tests (tests/foxglove).

export function stamp(header) {
  return `${header.stamp.sec}.${String(header.stamp.nanosec).padStart(9, "0")}`;
}

// GRID stamp=S.N size=WxH resolution=R unknown=A free=B occupied=C
export function gridLine(message) {
  let unknown = 0, free = 0, occupied = 0;
  for (const v of message.data) {
    if (v < 0) unknown++;
    else if (v === 0) free++;
    else if (v >= 50) occupied++;
  }
  const { width, height, resolution } = message.info;
  return `GRID stamp=${stamp(message.header)} size=${width}x${height} ` +
    `resolution=${resolution.toFixed(4)} unknown=${unknown} free=${free} occupied=${occupied}`;
}
