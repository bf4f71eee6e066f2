#ifndef XHMAP_DDS_SHM_CLEANUP_H_
#define XHMAP_DDS_SHM_CLEANUP_H_

#include <chrono>
#include <iosfwd>
#include <string>
#include <vector>

namespace xhmap::dds {

// Where Fast DDS keeps its shared-memory files on Linux.
inline constexpr char kSharedMemoryFolder[] = "/dev/shm";

struct StaleSharedMemoryOptions {
  std::string folder = kSharedMemoryFolder;
  // A lock file younger than this is left alone even when unlocked: its
  // creator may not have taken the lock yet (Fast DDS creates the file, then
  // locks it).
  std::chrono::milliseconds min_lock_age{1000};
  // How long to wait for a port's mutex held by someone else.
  std::chrono::milliseconds mutex_wait{100};
  // One line naming the removed files, when there are any; null: silent.
  std::ostream* log = nullptr;
};

// What RemoveStaleSharedMemory did, as file names inside the folder.
struct StaleSharedMemoryReport {
  std::vector<std::string> removed;
  // Lock files kept: locked by a live owner, too young, or the port's mutex
  // was busy; and ports without a lock file that are in use or could not be
  // examined.
  std::vector<std::string> kept;
};

// Removes the shared-memory files of Fast DDS participants that died
// without releasing them (SIGKILL, crash), by the test Fast DDS 2.9 itself
// uses to call a segment or port a zombie:
//   - segment fastrtps_<id> with lock fastrtps_<id>_el, whose owner holds an
//     exclusive flock on the lock file for as long as it lives;
//   - port fastrtps_port<N> with lock fastrtps_port<N>_el (one reader,
//     exclusive flock) or fastrtps_port<N>_sl (readers hold shared flocks),
//     and the port's mutex, the POSIX semaphore sem.fastrtps_port<N>_mutex.
// A lock file on which this process can take an exclusive flock at once has
// no live owner; its segment or port goes with it. A port is examined only
// while holding its mutex, as Fast DDS does (a port whose mutex is missing
// or busy is kept), and its files, the mutex last, are removed before that
// mutex is released.
//
// A port without any lock file (no reader: one that writers created, or
// whose reader closed it) that no process has open or mapped goes too, with
// its mutex. Fast DDS removes a port when its last user closes it, by a
// reference count in the port itself, which a SIGKILLed writer never
// decrements: such a port would otherwise stay for good. "No process has it
// open or mapped" is the kernel's: a write lease on the file is granted only
// then (fcntl F_SETLEASE), and every Fast DDS process maps the ports it
// reads or writes from opening them to closing them, and opens one only
// while holding its mutex, which this process then holds. Segment files
// without a lock file are never touched.
//
// A data sharing pool fast_datasharing_<guid> that no process has open or
// mapped goes too: its endpoint maps it for as long as it lives. Nothing is
// thrown: what cannot be examined or removed is kept.
StaleSharedMemoryReport RemoveStaleSharedMemory(const StaleSharedMemoryOptions& options);

// The same in /dev/shm with the default options, logging to std::cout.
StaleSharedMemoryReport RemoveStaleSharedMemory();

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_SHM_CLEANUP_H_
