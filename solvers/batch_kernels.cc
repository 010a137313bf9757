#include "solvers/batch_kernels.h"

#include <cstdlib>
#include <string>
#include <string_view>

#include "models/core/error.h"

namespace omnilrf::solvers {
namespace internal {
namespace {

// (NaN too: the comparisons below map it to 0). The vector kernels compute the same expression
// and agree with this one up to float rounding (tests/solvers/objective_test.cc).
template <bool kNearest>
void PortableKernel(const KernelInput& in, const PoseTerms* poses, size_t count, float* sums,
                    const float* bounds) {
  for (size_t k = 0; k < count; ++k) {
    const PoseTerms p = poses[k];
    float sum = 0.0f;
    for (size_t i = 0; i < in.n; ++i) {
      if (bounds && i % kBoundCheckPoints == 0 && sum >= bounds[k]) break;
      const float u = p.a * in.px[i] - p.b * in.py[i] + p.tu;
      const float v = p.b * in.px[i] + p.a * in.py[i] + p.tv;
      const float uc = std::min(u > 0.0f ? u : 0.0f, in.u_max);
      const float vc = std::min(v > 0.0f ? v : 0.0f, in.v_max);
      const int iu = static_cast<int>(uc);
      const int iv = static_cast<int>(vc);
      const std::uint64_t cell = CellAt(in, iu, iv);
      const float q00 = static_cast<float>(cell & 0xFFFF);
      float d = q00;
      if constexpr (!kNearest) {
        const float q10 = static_cast<float>((cell >> 16) & 0xFFFF);
        const float q01 = static_cast<float>((cell >> 32) & 0xFFFF);
        const float q11 = static_cast<float>(cell >> 48);
        const float fu = uc - static_cast<float>(iu);
        const float fv = vc - static_cast<float>(iv);
        const float d0 = q00 + fu * (q10 - q00);
        const float d1 = q01 + fu * (q11 - q01);
        d = d0 + fv * (d1 - d0);
      }
      sum += in.pw[i] * d * d;
    }
    sums[k] = sum;
  }
}

bool DetectKernel(BatchKernel kernel) {
  switch (kernel) {
    case BatchKernel::kPortable:
      return true;
#ifdef OMNILRF_X86_KERNELS
    case BatchKernel::kAvx2:
      __builtin_cpu_init();
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case BatchKernel::kAvx512:
      __builtin_cpu_init();
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
    default:
      return false;
  }
}

}  // namespace

void PortableSums(bool nearest, const KernelInput& in, const PoseTerms* poses, size_t count,
                  float* sums, const float* bounds) {
  nearest ? PortableKernel<true>(in, poses, count, sums, bounds)
          : PortableKernel<false>(in, poses, count, sums, bounds);
}

bool CpuHas(BatchKernel kernel) {
  static const bool has[3] = {DetectKernel(BatchKernel::kPortable),
                              DetectKernel(BatchKernel::kAvx2), DetectKernel(BatchKernel::kAvx512)};
  const auto k = static_cast<size_t>(kernel);
  return k < 3 && has[k];
}

void RunKernel(BatchKernel kernel, bool nearest, const KernelInput& in, const PoseTerms* poses,
               size_t count, float* sums, const float* bounds) {
  switch (kernel) {
    case BatchKernel::kAvx512:
      Avx512Sums(nearest, in, poses, count, sums, bounds);
      return;
    case BatchKernel::kAvx2:
      Avx2Sums(nearest, in, poses, count, sums, bounds);
      return;
    case BatchKernel::kPortable:
      break;
  }
  PortableSums(nearest, in, poses, count, sums, bounds);
}

}  // namespace internal

using internal::CpuHas;

namespace {

// The widest kernel the CPU runs, unless OMNILRF_KERNEL names one.
BatchKernel ChooseKernel() {
  const char* forced = std::getenv("OMNILRF_KERNEL");
  if (forced == nullptr || *forced == '\0') {
    return CpuHas(BatchKernel::kAvx512) ? BatchKernel::kAvx512
           : CpuHas(BatchKernel::kAvx2) ? BatchKernel::kAvx2
                                        : BatchKernel::kPortable;
  }
  for (BatchKernel kernel : {BatchKernel::kPortable, BatchKernel::kAvx2, BatchKernel::kAvx512}) {
    if (std::string_view(forced) != ToString(kernel)) continue;
    if (!CpuHas(kernel)) {
      throw core::InvalidOptions(std::string("OMNILRF_KERNEL=") + forced +
                                 ": this CPU cannot run that kernel (avx2 needs AVX2 + FMA, "
                                 "avx512 needs AVX-512F + BW)");
    }
    return kernel;
  }
  throw core::InvalidOptions(std::string("OMNILRF_KERNEL=") + forced +
                             ": unknown kernel; known: portable, avx2, avx512");
}

}  // namespace

BatchKernel ActiveBatchKernel() {
  static const BatchKernel kernel = ChooseKernel();
  return kernel;
}

bool BatchKernelAvailable(BatchKernel kernel) { return CpuHas(kernel); }

const char* ToString(BatchKernel kernel) {
  switch (kernel) {
    case BatchKernel::kPortable:
      return "portable";
    case BatchKernel::kAvx2:
      return "avx2";
    case BatchKernel::kAvx512:
      return "avx512";
  }
  return "?";
}

}  // namespace omnilrf::solvers
