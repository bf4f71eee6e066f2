// Which row kernels this CPU runs, and the table of each set.

#include "services/obstacle/xh/xh_stage_internal.h"

namespace xhmap::xh {
namespace {

// Every set, fastest first; each needs what the sets after it need.
constexpr Kernels kFastestFirst[] = {Kernels::kAvx512, Kernels::kAvx2, Kernels::kSse2,
                                     Kernels::kPortable};

bool CpuRuns(Kernels kernels) {
  switch (kernels) {
    case Kernels::kPortable:
      return true;
#if XHMAP_XH_X86
    case Kernels::kSse2:
      return true;  // part of x86-64
    case Kernels::kAvx2: {
      // May run before the constructor that fills the CPU model (tests
      // list the sets during static initialisation).
      __builtin_cpu_init();
      static const bool runs = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi");
      return runs;
    }
    case Kernels::kAvx512: {
      // The AVX-512 set samples rolled rows with the AVX2 kernels.
      static const bool runs = CpuRuns(Kernels::kAvx2) && __builtin_cpu_supports("avx512f") &&
                               __builtin_cpu_supports("avx512bw") &&
                               __builtin_cpu_supports("avx512vl") &&
                               __builtin_cpu_supports("avx512dq");
      return runs;
    }
#endif
    default:
      return false;
  }
}

}  // namespace

Kernels ResolveKernels(Kernels requested) {
  if (requested == Kernels::kBest) {
    // Measured once: AVX-512 is not faster than AVX2 on every CPU that
    // has it.
    static const Kernels best = CpuRuns(Kernels::kAvx512)
                                    ? internal::MeasureFaster(Kernels::kAvx512, Kernels::kAvx2)
                                    : ResolveKernels(Kernels::kAvx512);
    return best;
  }
  bool at_or_below = false;
  for (const Kernels k : kFastestFirst) {
    at_or_below = at_or_below || k == requested;
    if (at_or_below && CpuRuns(k)) return k;
  }
  return Kernels::kPortable;
}

std::vector<Kernels> SupportedKernels() {
  std::vector<Kernels> supported;
  for (const Kernels k : kFastestFirst) {
    if (CpuRuns(k)) supported.push_back(k);
  }
  return supported;
}

const char* KernelsName(Kernels kernels) {
  switch (kernels) {
    case Kernels::kBest:
      return "best";
    case Kernels::kAvx512:
      return "avx512";
    case Kernels::kAvx2:
      return "avx2";
    case Kernels::kSse2:
      return "sse2";
    case Kernels::kPortable:
      return "portable";
  }
  return "unknown";
}

const internal::RowKernels& internal::KernelTable(Kernels requested) {
  switch (ResolveKernels(requested)) {
#if XHMAP_XH_X86
    case Kernels::kAvx512:
      return Avx512Kernels();
    case Kernels::kAvx2:
      return Avx2Kernels();
    case Kernels::kSse2:
      return Sse2Kernels();
#endif
    default:
      return PortableKernels();
  }
}

}  // namespace xhmap::xh
