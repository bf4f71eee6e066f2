#ifndef XHMAP_TESTS_FUZZ_FUZZ_SUPPORT_H_
#define XHMAP_TESTS_FUZZ_FUZZ_SUPPORT_H_

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <unistd.h>

// Shared pieces of the libFuzzer targets. A target aborts only when the code
// under test breaks its own contract (sanitizer reports, escaping
// exceptions, the checks below); input the code rejects is not a finding.
namespace xhmap::fuzz {

// The largest serialized sample the message targets accept [bytes]: the
// readers' default limit (ReaderLimits::max_sample_bytes).
constexpr std::uint32_t kMaxSampleBytes = 16u << 20;

// Aborts with the broken contract; libFuzzer then saves the input.
#define XHMAP_FUZZ_CHECK(condition)                                                         \
  do {                                                                                      \
    if (!(condition)) {                                                                     \
      std::fprintf(stderr, "%s:%d: contract broken: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                         \
    }                                                                                       \
  } while (false)

// Keeps a computed value alive so that reads the checks depend on are not
// optimised away.
template <typename T>
void Keep(const T& value) {
  asm volatile("" : : "g"(&value) : "memory");
}

// True for one input in 'every', picked by a hash of its bytes (FNV-1a), so
// a saved input replays the same way. For costly steps (drawing pictures)
// that would otherwise hold a target to a few hundred inputs a second.
inline bool OneIn(std::uint32_t every, const std::uint8_t* data, std::size_t size) {
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 16777619u;
  return h % every == 0;
}

// A file of this process that each input is written to, for readers that
// take a path. Lives on tmpfs when there is one.
class ScratchFile {
 public:
  explicit ScratchFile(const std::string& extension) {
    const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    path_ = std::string(dir) + "/xhmap_fuzz_" + std::to_string(getpid()) + extension;
  }
  ~ScratchFile() { std::remove(path_.c_str()); }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  // Replaces the file's content with 'data'.
  const std::string& Write(const std::uint8_t* data, std::size_t size) {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (f == nullptr || (size > 0 && std::fwrite(data, 1, size, f) != size)) {
      std::perror(path_.c_str());
      std::abort();
    }
    std::fclose(f);
    return path_;
  }

 private:
  std::string path_;
};

}  // namespace xhmap::fuzz

#endif  // XHMAP_TESTS_FUZZ_FUZZ_SUPPORT_H_
