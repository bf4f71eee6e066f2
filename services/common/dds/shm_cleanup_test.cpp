#include "services/common/dds/shm_cleanup.h"

#include <fcntl.h>
#include <semaphore.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/testing/temp_dir.h"

namespace xhmap::dds {
namespace {

constexpr char kSegment[] = "fastrtps_0123456789abcdef";
constexpr char kSegmentLock[] = "fastrtps_0123456789abcdef_el";
constexpr char kPort[] = "fastrtps_port7411";
constexpr char kPortLock[] = "fastrtps_port7411_el";
constexpr char kPortMutex[] = "sem.fastrtps_port7411_mutex";
constexpr char kSharedPort[] = "fastrtps_port7400";
constexpr char kSharedPortLock[] = "fastrtps_port7400_sl";
constexpr char kSharedPortMutex[] = "sem.fastrtps_port7400_mutex";
constexpr char kPool[] = "fast_datasharing_01.0f.78.fd.1a.67.06.73.00.00.00.00_0.0.2.3";

// A child process that does 'hold' (true when that worked), tells the
// parent, then keeps what it holds until it is stopped: a live Fast DDS
// process as far as the clean-up can tell.
class HoldingChild {
 public:
  explicit HoldingChild(const std::function<bool()>& hold) {
    int ready[2];
    EXPECT_EQ(::pipe(ready), 0);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::close(ready[0]);
      const char ok = hold() ? '1' : '0';
      if (::write(ready[1], &ok, 1) != 1) ::_exit(1);
      ::pause();
      ::_exit(0);
    }
    ::close(ready[1]);
    char ok = '0';
    EXPECT_EQ(::read(ready[0], &ok, 1), 1);
    ::close(ready[0]);
    holds_ = ok == '1';
  }
  ~HoldingChild() { Stop(); }
  HoldingChild(const HoldingChild&) = delete;
  HoldingChild& operator=(const HoldingChild&) = delete;

  void Stop() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }
  bool holds() const { return holds_; }

 private:
  pid_t pid_ = -1;
  bool holds_ = false;
};

// A child holding a flock on 'path' ('operation' LOCK_EX or LOCK_SH), as a
// participant holds its segment's and ports' lock files.
HoldingChild HoldLock(const std::string& path, int operation) {
  return HoldingChild([&] {
    const int fd = ::open(path.c_str(), O_RDONLY);
    return fd >= 0 && ::flock(fd, operation | LOCK_NB) == 0;
  });
}

// A child that has 'path' open or mapped, as a Fast DDS process has the
// ports it writes to or reads from: mapped read-write, its descriptor
// closed ('map'), or just open read-only.
HoldingChild UseFile(const std::string& path, bool map) {
  return HoldingChild([&] {
    const int fd = ::open(path.c_str(), map ? O_RDWR : O_RDONLY);
    if (fd < 0 || !map) return fd >= 0;
    const bool mapped =
        ::mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0) != MAP_FAILED;
    ::close(fd);
    return mapped;
  });
}

class StaleSharedMemoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // In /dev/shm when there is one: the file system Fast DDS uses (the
    // test whether a port is in use relies on file leases).
    try {
      dir_ = std::make_unique<xhmap::testing::TempDir>("shm_cleanup", "/dev/shm");
    } catch (const std::runtime_error&) {
      dir_ = std::make_unique<xhmap::testing::TempDir>("shm_cleanup");
    }
    folder_ = dir_->path().string();
    options_.folder = folder_;
  }

  std::string Path(const std::string& name) const { return folder_ + "/" + name; }

  // An empty file last modified 'age_s' seconds ago.
  void MakeFile(const std::string& name, int age_s = 60) {
    const int fd = ::open(Path(name).c_str(), O_CREAT | O_WRONLY, 0666);
    ASSERT_GE(fd, 0);
    ::close(fd);
    SetAge(name, age_s);
  }

  void SetAge(const std::string& name, int age_s) {
    timespec times[2];
    ::clock_gettime(CLOCK_REALTIME, &times[0]);
    times[0].tv_sec -= age_s;
    times[1] = times[0];
    ASSERT_EQ(::utimensat(AT_FDCWD, Path(name).c_str(), times, 0), 0);
  }

  // A process-shared semaphore file as sem_open makes it, with count
  // 'value' (1: the port's mutex is free, 0: someone holds it).
  void MakeSemaphore(const std::string& name, unsigned value) {
    const int fd = ::open(Path(name).c_str(), O_CREAT | O_RDWR, 0666);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, sizeof(sem_t)), 0);
    void* map = ::mmap(nullptr, sizeof(sem_t), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    ::close(fd);
    ASSERT_NE(map, MAP_FAILED);
    ASSERT_EQ(::sem_init(static_cast<sem_t*>(map), 1, value), 0);
    ::munmap(map, sizeof(sem_t));
  }

  // The count of semaphore file 'name'.
  int SemaphoreValue(const std::string& name) {
    const int fd = ::open(Path(name).c_str(), O_RDWR);
    if (fd < 0) return -1;
    void* map = ::mmap(nullptr, sizeof(sem_t), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    ::close(fd);
    int value = -1;
    if (map != MAP_FAILED) {
      ::sem_getvalue(static_cast<sem_t*>(map), &value);
      ::munmap(map, sizeof(sem_t));
    }
    return value;
  }

  bool Exists(const std::string& name) const { return std::filesystem::exists(Path(name)); }

  // What a SIGKILLed participant leaves: its segment and its port.
  void MakeDeadParticipant() {
    MakeFile(kSegment);
    MakeFile(kSegmentLock);
    MakeFile(kPort);
    MakeFile(kPortLock);
    MakeSemaphore(kPortMutex, 1);
  }

  static std::vector<std::string> Sorted(std::vector<std::string> v) {
    std::sort(v.begin(), v.end());
    return v;
  }

  std::unique_ptr<xhmap::testing::TempDir> dir_;
  std::string folder_;
  StaleSharedMemoryOptions options_;
};

TEST_F(StaleSharedMemoryTest, RemovesTheFilesOfADeadParticipant) {
  MakeDeadParticipant();
  std::ostringstream log;
  options_.log = &log;
  const StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_EQ(Sorted(report.removed), Sorted({kSegment, kSegmentLock, kPort, kPortLock, kPortMutex}));
  EXPECT_TRUE(report.kept.empty());
  EXPECT_TRUE(std::filesystem::is_empty(folder_));
  EXPECT_NE(log.str().find(kPortMutex), std::string::npos) << log.str();
}

TEST_F(StaleSharedMemoryTest, KeepsASegmentWhoseOwnerHoldsItsLock) {
  MakeDeadParticipant();
  const HoldingChild owner = HoldLock(Path(kSegmentLock), LOCK_EX);
  ASSERT_TRUE(owner.holds());
  const StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_TRUE(Exists(kSegment));
  EXPECT_TRUE(Exists(kSegmentLock));
  EXPECT_EQ(report.kept, std::vector<std::string>{kSegmentLock});
  // The dead port beside it still goes.
  EXPECT_FALSE(Exists(kPort));
  EXPECT_FALSE(Exists(kPortLock));
  EXPECT_FALSE(Exists(kPortMutex));
}

TEST_F(StaleSharedMemoryTest, KeepsAPortWhoseReaderHoldsItsLock) {
  MakeDeadParticipant();
  const HoldingChild reader = HoldLock(Path(kPortLock), LOCK_EX);
  ASSERT_TRUE(reader.holds());
  const StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_TRUE(Exists(kPort));
  EXPECT_TRUE(Exists(kPortLock));
  EXPECT_TRUE(Exists(kPortMutex));
  EXPECT_EQ(SemaphoreValue(kPortMutex), 1) << "the port's mutex is given back";
  EXPECT_EQ(report.kept, std::vector<std::string>{kPortLock});
  EXPECT_FALSE(Exists(kSegment));
}

TEST_F(StaleSharedMemoryTest, SharedPortGoesOnlyWhenNoReaderHoldsIt) {
  MakeFile(kSharedPort);
  MakeFile(kSharedPortLock);
  MakeSemaphore(kSharedPortMutex, 1);
  {
    const HoldingChild reader = HoldLock(Path(kSharedPortLock), LOCK_SH);
    ASSERT_TRUE(reader.holds());
    RemoveStaleSharedMemory(options_);
    EXPECT_TRUE(Exists(kSharedPort));
    EXPECT_TRUE(Exists(kSharedPortLock));
    EXPECT_TRUE(Exists(kSharedPortMutex));
  }
  const StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_EQ(Sorted(report.removed), Sorted({kSharedPort, kSharedPortLock, kSharedPortMutex}));
}

TEST_F(StaleSharedMemoryTest, KeepsAPortWhoseMutexIsHeld) {
  MakeDeadParticipant();
  ::unlink(Path(kPortMutex).c_str());
  MakeSemaphore(kPortMutex, 0);
  options_.mutex_wait = std::chrono::milliseconds(20);
  const StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_TRUE(Exists(kPort));
  EXPECT_TRUE(Exists(kPortLock));
  EXPECT_TRUE(Exists(kPortMutex));
  EXPECT_EQ(SemaphoreValue(kPortMutex), 0);
  EXPECT_EQ(report.kept, std::vector<std::string>{kPortLock});
}

TEST_F(StaleSharedMemoryTest, KeepsAPortWithoutMutex) {
  MakeDeadParticipant();
  ::unlink(Path(kPortMutex).c_str());
  RemoveStaleSharedMemory(options_);
  EXPECT_TRUE(Exists(kPort));
  EXPECT_TRUE(Exists(kPortLock));
}

TEST_F(StaleSharedMemoryTest, KeepsAYoungLockItsCreatorMayNotHaveTakenYet) {
  MakeDeadParticipant();
  SetAge(kSegmentLock, 0);
  SetAge(kPortLock, 0);
  const StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_TRUE(report.removed.empty());
  EXPECT_EQ(Sorted(report.kept), Sorted({kSegmentLock, kPortLock}));
  options_.min_lock_age = std::chrono::milliseconds(0);
  EXPECT_EQ(RemoveStaleSharedMemory(options_).removed.size(), 5u);
}

TEST_F(StaleSharedMemoryTest, LeavesSegmentsWithoutLockFilesAndOtherNamesAlone) {
  for (const char* name :
       {kSegment, "fastrtps_port7411_xl", "fastrtps_01234567_el", "other_port7411_el",
        "fastrtps_0123456789ABCDEF_el", "fastrtps_port123456", "fastrtps_portx",
        "fast_datasharing_01.0f_0.0.2.3"}) {
    MakeFile(name);
  }
  const StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_TRUE(report.removed.empty());
  EXPECT_TRUE(Exists(kSegment));
  EXPECT_TRUE(Exists("fastrtps_0123456789ABCDEF_el"));
  EXPECT_TRUE(Exists("fastrtps_port123456"));
  EXPECT_TRUE(Exists("fast_datasharing_01.0f_0.0.2.3"));
}

// A port whose reader closed it while the reference count in it still
// counts a SIGKILLed writer: Fast DDS never removes it.
TEST_F(StaleSharedMemoryTest, RemovesAPortWithoutReaderThatNoProcessUses) {
  MakeFile(kPort, 0);
  MakeSemaphore(kPortMutex, 1);
  const StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_EQ(Sorted(report.removed), Sorted({kPort, kPortMutex}));
  EXPECT_TRUE(report.kept.empty());
  EXPECT_TRUE(std::filesystem::is_empty(folder_));
}

// A live writer maps the port from opening it to closing it: removing the
// file would leave it writing into a port no later reader finds.
TEST_F(StaleSharedMemoryTest, KeepsAPortWithoutReaderThatAWriterHasMapped) {
  MakeFile(kPort);
  ASSERT_EQ(::truncate(Path(kPort).c_str(), 4096), 0);
  MakeSemaphore(kPortMutex, 1);
  HoldingChild writer = UseFile(Path(kPort), true);
  ASSERT_TRUE(writer.holds());
  StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_TRUE(report.removed.empty());
  EXPECT_EQ(report.kept, std::vector<std::string>{kPort});
  EXPECT_TRUE(Exists(kPort));
  EXPECT_TRUE(Exists(kPortMutex));
  EXPECT_EQ(SemaphoreValue(kPortMutex), 1) << "the port's mutex is given back";
  writer.Stop();
  report = RemoveStaleSharedMemory(options_);
  EXPECT_EQ(Sorted(report.removed), Sorted({kPort, kPortMutex}));
}

TEST_F(StaleSharedMemoryTest, KeepsAPortWithoutReaderThatAProcessHasOpen) {
  MakeFile(kPort);
  MakeSemaphore(kPortMutex, 1);
  const HoldingChild user = UseFile(Path(kPort), false);
  ASSERT_TRUE(user.holds());
  const StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_TRUE(report.removed.empty());
  EXPECT_TRUE(Exists(kPort));
  EXPECT_TRUE(Exists(kPortMutex));
}

TEST_F(StaleSharedMemoryTest, RemovesADataSharingPoolOnlyOnceNoProcessMapsIt) {
  MakeFile(kPool);
  ASSERT_EQ(::truncate(Path(kPool).c_str(), 4096), 0);
  HoldingChild writer = UseFile(Path(kPool), true);
  ASSERT_TRUE(writer.holds());
  StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_TRUE(report.removed.empty());
  EXPECT_EQ(report.kept, std::vector<std::string>{kPool});
  writer.Stop();
  report = RemoveStaleSharedMemory(options_);
  EXPECT_EQ(report.removed, std::vector<std::string>{kPool});
  EXPECT_TRUE(std::filesystem::is_empty(folder_));
}

// Someone holds the mutex: it may be opening the port this moment.
TEST_F(StaleSharedMemoryTest, KeepsAPortWithoutReaderWhoseMutexIsHeld) {
  MakeFile(kPort);
  MakeSemaphore(kPortMutex, 0);
  options_.mutex_wait = std::chrono::milliseconds(20);
  const StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_TRUE(report.removed.empty());
  EXPECT_EQ(report.kept, std::vector<std::string>{kPort});
  EXPECT_TRUE(Exists(kPort));
  EXPECT_EQ(SemaphoreValue(kPortMutex), 0);
}

TEST_F(StaleSharedMemoryTest, KeepsAPortWithoutReaderOrMutex) {
  MakeFile(kPort);
  const StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_TRUE(report.removed.empty());
  EXPECT_TRUE(Exists(kPort));
}

TEST_F(StaleSharedMemoryTest, MissingFolderIsNothingToDo) {
  options_.folder = folder_ + "/absent";
  const StaleSharedMemoryReport report = RemoveStaleSharedMemory(options_);
  EXPECT_TRUE(report.removed.empty());
  EXPECT_TRUE(report.kept.empty());
}

}  // namespace
}  // namespace xhmap::dds
