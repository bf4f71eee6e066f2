#include "services/common/dds/shm_cleanup.h"

#include <fcntl.h>
#include <semaphore.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <regex>
#include <set>

namespace xhmap::dds {
namespace {

// Fast DDS's names (SharedMemTransport's domain "fastrtps"): a segment is
// named after a 16-hex-digit UUID, a port after its number.
const std::regex kSegmentLock("fastrtps_([0-9a-f]{16})_el");
const std::regex kPortLock("fastrtps_port([0-9]{1,5})_(el|sl)");
const std::regex kPortFile("fastrtps_port([0-9]{1,5})");
// A data sharing pool, named after its endpoint's GUID.
const std::regex kDataSharingPool(
    "fast_datasharing_([0-9a-f]{2}\\.){11}[0-9a-f]{2}_[0-9a-f]{1,8}(\\.[0-9a-f]{1,8}){3}");

std::string SegmentName(const std::string& id) { return "fastrtps_" + id; }
std::string PortName(const std::string& port) { return "fastrtps_port" + port; }
// glibc keeps the named semaphore "/NAME" as the file sem.NAME.
std::string PortMutexFile(const std::string& port) { return "sem." + PortName(port) + "_mutex"; }

// An exclusive flock this process took on an existing lock file; released
// (by closing the file) on destruction.
class LockFileProbe {
 public:
  enum class Result { kFree, kHeld, kYoung, kMissing, kError };

  LockFileProbe() = default;
  ~LockFileProbe() {
    if (fd_ >= 0) ::close(fd_);
  }
  LockFileProbe(const LockFileProbe&) = delete;
  LockFileProbe& operator=(const LockFileProbe&) = delete;
  LockFileProbe(LockFileProbe&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

  // kFree: the lock is now ours, so no live process holds it (Fast DDS's
  // owners keep it from creation to exit; the kernel drops it when they
  // die). kHeld: someone holds it. kYoung: free but modified less than
  // 'min_age' ago, so its creator may be about to lock it; released.
  Result Take(const std::string& path, std::chrono::milliseconds min_age) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd_ < 0) return errno == ENOENT ? Result::kMissing : Result::kError;
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const Result r = errno == EWOULDBLOCK ? Result::kHeld : Result::kError;
      Release();
      return r;
    }
    struct stat st {};
    timespec now{};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode) || ::clock_gettime(CLOCK_REALTIME, &now)) {
      Release();
      return Result::kError;
    }
    const auto age = std::chrono::seconds(now.tv_sec - st.st_mtim.tv_sec) +
                     std::chrono::nanoseconds(now.tv_nsec - st.st_mtim.tv_nsec);
    if (age < min_age) {
      Release();
      return Result::kYoung;
    }
    return Result::kFree;
  }

 private:
  void Release() {
    ::close(fd_);
    fd_ = -1;
  }

  int fd_ = -1;
};

// A port's mutex: Boost's named_mutex over a POSIX named semaphore (count 1
// when free). The semaphore file is mapped directly, as glibc's sem_open
// does, so that it can live in any folder.
class PortMutex {
 public:
  enum class Result { kLocked, kMissing, kBusy, kError };

  PortMutex() = default;
  ~PortMutex() {
    if (sem_ != nullptr) {
      if (locked_) ::sem_post(sem_);
      ::munmap(sem_, sizeof(sem_t));
    }
  }
  PortMutex(const PortMutex&) = delete;
  PortMutex& operator=(const PortMutex&) = delete;

  Result Lock(const std::string& path, std::chrono::milliseconds wait) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) return errno == ENOENT ? Result::kMissing : Result::kError;
    struct stat st {};
    void* map = MAP_FAILED;
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) &&
        st.st_size >= static_cast<off_t>(sizeof(sem_t))) {
      map = ::mmap(nullptr, sizeof(sem_t), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    }
    ::close(fd);
    if (map == MAP_FAILED) return Result::kError;
    sem_ = static_cast<sem_t*>(map);
    timespec deadline{};
    ::clock_gettime(CLOCK_REALTIME, &deadline);
    const long long ns = deadline.tv_nsec + static_cast<long long>(wait.count()) * 1000000LL;
    deadline.tv_sec += static_cast<time_t>(ns / 1000000000LL);
    deadline.tv_nsec = static_cast<long>(ns % 1000000000LL);
    int rc;
    while ((rc = ::sem_timedwait(sem_, &deadline)) != 0 && errno == EINTR) {
    }
    if (rc != 0) return errno == ETIMEDOUT ? Result::kBusy : Result::kError;
    locked_ = true;
    return Result::kLocked;
  }

 private:
  sem_t* sem_ = nullptr;
  bool locked_ = false;
};

// Whether any process but this one has the file at 'path' open or mapped
// (a mapping keeps its file open): the kernel grants a write lease only when
// no one else has. The lease is given back at once. Were it broken
// meanwhile (someone opening the file), the kernel would signal this
// process; SIGURG, ignored by default, instead of SIGIO, which would end it.
enum class FileUse { kUnused, kInUse, kMissing, kError };

FileUse UseOf(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) return errno == ENOENT ? FileUse::kMissing : FileUse::kError;
  FileUse use = FileUse::kError;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::fcntl(fd, F_SETSIG, SIGURG) == 0) {
    if (::fcntl(fd, F_SETLEASE, F_WRLCK) == 0) {
      ::fcntl(fd, F_SETLEASE, F_UNLCK);
      use = FileUse::kUnused;
    } else if (errno == EAGAIN) {
      use = FileUse::kInUse;
    }
  }
  ::close(fd);
  return use;
}

class Cleaner {
 public:
  Cleaner(const StaleSharedMemoryOptions& options, StaleSharedMemoryReport& report)
      : options_(options), report_(report) {}

  void Segment(const std::string& id) {
    const std::string lock = SegmentName(id) + "_el";
    LockFileProbe probe;
    const LockFileProbe::Result r = probe.Take(Path(lock), options_.min_lock_age);
    if (r == LockFileProbe::Result::kMissing) return;
    if (r != LockFileProbe::Result::kFree) {
      report_.kept.push_back(lock);
      return;
    }
    // Removed while the lock is ours: a peer checking the owner meanwhile
    // finds it locked and leaves the segment alone.
    Remove(SegmentName(id));
    Remove(lock);
  }

  // 'locks': the port's lock files present (_el, _sl). Without the port's
  // mutex nothing is decided: a process opening the port holds it while it
  // replaces a zombie port and locks the new one.
  void Port(const std::string& port, const std::vector<std::string>& locks) {
    PortMutex mutex;
    if (mutex.Lock(Path(PortMutexFile(port)), options_.mutex_wait) != PortMutex::Result::kLocked) {
      report_.kept.insert(report_.kept.end(), locks.begin(), locks.end());
      return;
    }
    std::vector<LockFileProbe> probes(locks.size());
    std::vector<std::string> taken;
    for (std::size_t i = 0; i < locks.size(); ++i) {
      const LockFileProbe::Result r = probes[i].Take(Path(locks[i]), options_.min_lock_age);
      if (r == LockFileProbe::Result::kFree) {
        taken.push_back(locks[i]);
      } else if (r != LockFileProbe::Result::kMissing) {
        report_.kept.insert(report_.kept.end(), locks.begin(), locks.end());
        return;
      }
    }
    if (taken.empty()) return;
    // Fast DDS's own order when a port goes: the segment, then its mutex
    // while holding it.
    Remove(PortName(port));
    for (const auto& lock : taken) Remove(lock);
    Remove(PortMutexFile(port));
  }

  // A port without lock files: no reader has it. Under its mutex no Fast
  // DDS process can open it, so if none has it open or mapped now, none
  // uses it and none will find it before it is gone.
  void UnusedPort(const std::string& port) {
    PortMutex mutex;
    if (mutex.Lock(Path(PortMutexFile(port)), options_.mutex_wait) != PortMutex::Result::kLocked) {
      report_.kept.push_back(PortName(port));
      return;
    }
    for (const char* lock : {"_el", "_sl"}) {
      if (::access(Path(PortName(port) + lock).c_str(), F_OK) == 0) {
        report_.kept.push_back(PortName(port));
        return;
      }
    }
    const FileUse use = UseOf(Path(PortName(port)));
    if (use == FileUse::kMissing) return;
    if (use != FileUse::kUnused) {
      report_.kept.push_back(PortName(port));
      return;
    }
    Remove(PortName(port));
    Remove(PortMutexFile(port));
  }

  // A data sharing pool: its writer (or reader) maps it from creating it to
  // removing it, and the endpoints sharing it map it while matched, so one
  // that no process has open or mapped belongs to none.
  void DataSharingPool(const std::string& name) {
    const FileUse use = UseOf(Path(name));
    if (use == FileUse::kMissing) return;
    if (use != FileUse::kUnused) {
      report_.kept.push_back(name);
      return;
    }
    Remove(name);
  }

 private:
  std::string Path(const std::string& name) const { return options_.folder + "/" + name; }

  void Remove(const std::string& name) {
    if (::unlink(Path(name).c_str()) == 0) report_.removed.push_back(name);
  }

  const StaleSharedMemoryOptions& options_;
  StaleSharedMemoryReport& report_;
};

}  // namespace

StaleSharedMemoryReport RemoveStaleSharedMemory(const StaleSharedMemoryOptions& options) {
  StaleSharedMemoryReport report;
  std::set<std::string> segments;
  std::map<std::string, std::vector<std::string>> ports;
  std::set<std::string> port_files;
  std::set<std::string> pools;
  std::error_code error;
  for (std::filesystem::directory_iterator it(options.folder, error), end; !error && it != end;
       it.increment(error)) {
    const std::string name = it->path().filename().string();
    std::smatch m;
    if (std::regex_match(name, m, kSegmentLock)) {
      segments.insert(m[1]);
    } else if (std::regex_match(name, m, kPortLock)) {
      ports[m[1]].push_back(name);
    } else if (std::regex_match(name, m, kPortFile)) {
      port_files.insert(m[1]);
    } else if (std::regex_match(name, kDataSharingPool)) {
      pools.insert(name);
    }
  }
  Cleaner cleaner(options, report);
  for (const auto& id : segments) cleaner.Segment(id);
  for (auto& [port, locks] : ports) {
    std::sort(locks.begin(), locks.end());
    cleaner.Port(port, locks);
  }
  for (const auto& port : port_files) {
    if (ports.count(port) == 0) cleaner.UnusedPort(port);
  }
  for (const auto& pool : pools) cleaner.DataSharingPool(pool);
  if (options.log != nullptr && !report.removed.empty()) {
    *options.log << "removed stale Fast DDS shared-memory files of processes that are gone:";
    for (const auto& name : report.removed) *options.log << " " << name;
    *options.log << std::endl;
  }
  return report;
}

StaleSharedMemoryReport RemoveStaleSharedMemory() {
  StaleSharedMemoryOptions options;
  options.log = &std::cout;
  return RemoveStaleSharedMemory(options);
}

}  // namespace xhmap::dds
