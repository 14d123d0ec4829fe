// scripts/kernel_instructions.sh: instructions per call of the kernels against
// the libm forms they replace
// (callgrind, difference of two loop lengths; each form behind one noinline
// call, the empty form subtracted). Inputs in the ranges the paper's runs
// visit: [-1.5, 1.5] (headings, and the magnitudes of ue and ve').
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "core/kernels/cbrt.hpp"
#include "core/kernels/power.hpp"
#include "core/kernels/sincos.hpp"

#define F(name) [[gnu::noinline]] double name(double psi, double y)
F(empty) { return psi + y; }
F(fast_sincos) { const usv::SinCos s = usv::fast_sincos(psi); return s.c + s.s + y; }
F(libm_sincos) { double s, c; ::sincos(psi, &s, &c); return s + c + y; }
F(cbrt_positive2) { return usv::cbrt_positive(std::fabs(psi)) + usv::cbrt_positive(std::fabs(y)); }
F(std_cbrt2) { return std::cbrt(std::fabs(psi)) + std::cbrt(std::fabs(y)); }
F(sig_pair_5_3_two) { usv::SigPair p, q; usv::sig_pair_5_3_two(psi, y, p, q); return p.first + p.second + q.first + q.second; }
F(sig_pair_5_3_x2) { const usv::SigPair p = usv::sig_pair_5_3(psi), q = usv::sig_pair_5_3(y); return p.first + p.second + q.first + q.second; }
F(power_sig_pair_x2) { static const usv::Power a(5, 3), b(1, 3); const usv::SigPair p = usv::sig_pair(psi, a, b), q = usv::sig_pair(y, a, b); return p.first + p.second + q.first + q.second; }
F(std_pow_x2) { const double ax = std::fabs(psi), ay = std::fabs(y);
  return std::copysign(std::pow(ax, 5.0 / 3), psi) + std::copysign(std::pow(ax, 1.0 / 3), psi) + std::copysign(std::pow(ay, 5.0 / 3), y) + std::copysign(std::pow(ay, 1.0 / 3), y); }

int main(int argc, char** argv) {
  const long n = std::atol(argv[1]);
  const char* mode = argv[2];
  std::vector<double> in(2 * n);
  double x = 0.123;
  for (long i = 0; i < 2 * n; ++i) { x = x * 1.000001 + 1e-7; in[i] = std::fmod(x * 37.0, 3.0) - 1.5 + 1e-4; }
  double (*f)(double, double) = empty;
#define M(name) if (!std::strcmp(mode, #name)) f = name;
  M(fast_sincos) M(libm_sincos) M(cbrt_positive2) M(std_cbrt2) M(sig_pair_5_3_two) M(sig_pair_5_3_x2) M(power_sig_pair_x2) M(std_pow_x2)
  double sum = 0;
  const long m = std::atol(argv[3]);
  for (long i = 0; i < m; ++i) sum += f(in[i], in[2 * n - 1 - i]);
  std::printf("%.17g\n", sum);
}
