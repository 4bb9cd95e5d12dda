// SPDX-License-Identifier: Apache-2.0
#include "dsp/fft.hpp"

#include <fftw3.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace torsion::dsp {
namespace {

// FFTW's float and double APIs behind one set of names.
template <class T>
struct Fftw;

template <>
struct Fftw<float> {
  using Plan = fftwf_plan;
  using Cx = fftwf_complex;
  static void* malloc(std::size_t b) { return fftwf_malloc(b); }
  static void free(void* p) { fftwf_free(p); }
  static Plan r2c(int n, float* i, Cx* o) { return fftwf_plan_dft_r2c_1d(n, i, o, FFTW_ESTIMATE | FFTW_PRESERVE_INPUT); }
  static Plan c2r(int n, Cx* i, float* o) { return fftwf_plan_dft_c2r_1d(n, i, o, FFTW_ESTIMATE | FFTW_DESTROY_INPUT); }
  static Plan c2c(int n, Cx* i, Cx* o, int sign) { return fftwf_plan_dft_1d(n, i, o, sign, FFTW_ESTIMATE); }
  static void exec_r2c(Plan p, float* i, Cx* o) { fftwf_execute_dft_r2c(p, i, o); }
  static void exec_c2r(Plan p, Cx* i, float* o) { fftwf_execute_dft_c2r(p, i, o); }
  static void exec_c2c(Plan p, Cx* i, Cx* o) { fftwf_execute_dft(p, i, o); }
  static void destroy(Plan p) { fftwf_destroy_plan(p); }
  static int align(const void* p) { return fftwf_alignment_of(static_cast<float*>(const_cast<void*>(p))); }
};

template <>
struct Fftw<double> {
  using Plan = fftw_plan;
  using Cx = fftw_complex;
  static void* malloc(std::size_t b) { return fftw_malloc(b); }
  static void free(void* p) { fftw_free(p); }
  static Plan r2c(int n, double* i, Cx* o) { return fftw_plan_dft_r2c_1d(n, i, o, FFTW_ESTIMATE | FFTW_PRESERVE_INPUT); }
  static Plan c2r(int n, Cx* i, double* o) { return fftw_plan_dft_c2r_1d(n, i, o, FFTW_ESTIMATE | FFTW_DESTROY_INPUT); }
  static Plan c2c(int n, Cx* i, Cx* o, int sign) { return fftw_plan_dft_1d(n, i, o, sign, FFTW_ESTIMATE); }
  static void exec_r2c(Plan p, double* i, Cx* o) { fftw_execute_dft_r2c(p, i, o); }
  static void exec_c2r(Plan p, Cx* i, double* o) { fftw_execute_dft_c2r(p, i, o); }
  static void exec_c2c(Plan p, Cx* i, Cx* o) { fftw_execute_dft(p, i, o); }
  static void destroy(Plan p) { fftw_destroy_plan(p); }
  static int align(const void* p) { return fftw_alignment_of(static_cast<double*>(const_cast<void*>(p))); }
};

template <class T>
typename Fftw<T>::Cx* as_fftw(std::complex<T>* p) noexcept {
  return reinterpret_cast<typename Fftw<T>::Cx*>(p);  // std::complex<T> is layout-compatible with T[2]
}

int checked_int(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(1) << 30) {
    throw std::invalid_argument(std::string(what) + ": FFT size " + std::to_string(n) + " is too large");
  }
  return static_cast<int>(n);
}

}  // namespace

std::mutex& fft_planner_mutex() noexcept {
  static std::mutex m;
  return m;
}

void import_fft_wisdom(const std::string& path) {
  std::lock_guard lock(fft_planner_mutex());
  // The float and double planners keep separate wisdom; a file made by fftwf-wisdom feeds the
  // float one, fftw-wisdom the double one. Accept either (or a concatenation: each importer
  // stops at the end of its own section).
  const bool f_ok = fftwf_import_wisdom_from_filename(path.c_str()) != 0;
  const bool d_ok = fftw_import_wisdom_from_filename(path.c_str()) != 0;
  if (!f_ok && !d_ok) {
    throw std::runtime_error("FFTW wisdom: cannot read or parse '" + path + "'");
  }
}

std::size_t good_fft_size(std::size_t min_size) noexcept {
  if (min_size <= 1) return 1;
  std::size_t best = 1;
  while (best < min_size) best *= 2;  // a power of two is always a candidate
  for (std::size_t p7 = 1; p7 < best; p7 *= 7) {
    for (std::size_t p5 = p7; p5 < best; p5 *= 5) {
      for (std::size_t p3 = p5; p3 < best; p3 *= 3) {
        std::size_t v = p3;
        while (v < min_size) v *= 2;
        if (v < best) best = v;
      }
    }
  }
  return best;
}

void* fftw_aligned_alloc(std::size_t bytes) {
  void* p = fftwf_malloc(bytes == 0 ? 1 : bytes);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void fftw_aligned_free(void* p) noexcept { fftwf_free(p); }

// ---------------------------------------------------------------------------------------------
template <class T>
struct BasicRealFft<T>::Impl {
  using F = Fftw<T>;
  typename F::Plan fwd = nullptr;
  typename F::Plan inv = nullptr;
  AlignedVector<T> real_scratch;
  AlignedVector<std::complex<T>> cx_scratch;
  ~Impl() {
    std::lock_guard lock(fft_planner_mutex());
    if (fwd) F::destroy(fwd);
    if (inv) F::destroy(inv);
  }
};

template <class T>
BasicRealFft<T>::BasicRealFft(std::size_t n) : n_(n) {
  if (n < 2) throw std::invalid_argument("RealFft: size " + std::to_string(n) + " < 2");
  const int ni = checked_int(n, "RealFft");
  impl_ = std::make_unique<Impl>();
  impl_->real_scratch.assign(n, T{});
  impl_->cx_scratch.assign(n / 2 + 1, std::complex<T>{});
  {
    std::lock_guard lock(fft_planner_mutex());
    impl_->fwd = Impl::F::r2c(ni, impl_->real_scratch.data(), as_fftw(impl_->cx_scratch.data()));
    impl_->inv = Impl::F::c2r(ni, as_fftw(impl_->cx_scratch.data()), impl_->real_scratch.data());
  }
  if (!impl_->fwd || !impl_->inv) throw std::runtime_error("RealFft: FFTW could not plan size " + std::to_string(n));
}

template <class T>
BasicRealFft<T>::~BasicRealFft() = default;
template <class T>
BasicRealFft<T>::BasicRealFft(BasicRealFft&&) noexcept = default;
template <class T>
BasicRealFft<T>& BasicRealFft<T>::operator=(BasicRealFft&&) noexcept = default;

template <class T>
bool BasicRealFft<T>::forward(std::span<const T> in, std::span<std::complex<T>> out) const noexcept {
  if (!impl_ || in.size() != n_ || out.size() < bins()) return false;
  using F = typename Impl::F;
  // Out-of-place r2c preserves its input (planned with FFTW_PRESERVE_INPUT), so aligned caller
  // arrays are used directly and concurrent calls on one object are safe.
  T* src = const_cast<T*>(in.data());
  if (F::align(src) != F::align(impl_->real_scratch.data())) {
    src = impl_->real_scratch.data();
    std::memcpy(src, in.data(), n_ * sizeof(T));
  }
  std::complex<T>* dst = out.data();
  if (F::align(dst) != F::align(impl_->cx_scratch.data())) dst = impl_->cx_scratch.data();
  F::exec_r2c(impl_->fwd, src, as_fftw(dst));
  if (dst != out.data()) std::memcpy(out.data(), dst, bins() * sizeof(std::complex<T>));
  return true;
}

template <class T>
bool BasicRealFft<T>::inverse(std::span<const std::complex<T>> in, std::span<T> out) const noexcept {
  if (!impl_ || in.size() < bins() || out.size() < n_) return false;
  using F = typename Impl::F;
  std::complex<T>* src = impl_->cx_scratch.data();
  std::memcpy(src, in.data(), bins() * sizeof(std::complex<T>));  // c2r destroys its input
  T* dst = out.data();
  if (F::align(dst) != F::align(impl_->real_scratch.data())) dst = impl_->real_scratch.data();
  F::exec_c2r(impl_->inv, as_fftw(src), dst);
  if (dst != out.data()) std::memcpy(out.data(), dst, n_ * sizeof(T));
  return true;
}

// ---------------------------------------------------------------------------------------------
template <class T>
struct BasicComplexFft<T>::Impl {
  using F = Fftw<T>;
  typename F::Plan fwd = nullptr;
  typename F::Plan inv = nullptr;
  typename F::Plan fwd_inplace = nullptr;
  typename F::Plan inv_inplace = nullptr;
  AlignedVector<std::complex<T>> a;
  AlignedVector<std::complex<T>> b;
  ~Impl() {
    std::lock_guard lock(fft_planner_mutex());
    for (auto p : {fwd, inv, fwd_inplace, inv_inplace}) {
      if (p) F::destroy(p);
    }
  }
  bool run(typename F::Plan out_of_place, typename F::Plan in_place, std::size_t n,
           const std::complex<T>* in, std::complex<T>* out) {
    const bool same = in == out;
    const bool aligned = F::align(in) == F::align(a.data()) && F::align(out) == F::align(a.data());
    if (aligned) {
      F::exec_c2c(same ? in_place : out_of_place, as_fftw(const_cast<std::complex<T>*>(in)), as_fftw(out));
      return true;
    }
    std::memcpy(a.data(), in, n * sizeof(std::complex<T>));
    F::exec_c2c(out_of_place, as_fftw(a.data()), as_fftw(b.data()));
    std::memcpy(out, b.data(), n * sizeof(std::complex<T>));
    return true;
  }
};

template <class T>
BasicComplexFft<T>::BasicComplexFft(std::size_t n) : n_(n) {
  if (n < 1) throw std::invalid_argument("ComplexFft: size 0");
  const int ni = checked_int(n, "ComplexFft");
  impl_ = std::make_unique<Impl>();
  impl_->a.assign(n, std::complex<T>{});
  impl_->b.assign(n, std::complex<T>{});
  {
    std::lock_guard lock(fft_planner_mutex());
    auto* a = as_fftw(impl_->a.data());
    auto* b = as_fftw(impl_->b.data());
    impl_->fwd = Impl::F::c2c(ni, a, b, FFTW_FORWARD);
    impl_->inv = Impl::F::c2c(ni, a, b, FFTW_BACKWARD);
    impl_->fwd_inplace = Impl::F::c2c(ni, a, a, FFTW_FORWARD);
    impl_->inv_inplace = Impl::F::c2c(ni, a, a, FFTW_BACKWARD);
  }
  if (!impl_->fwd || !impl_->inv || !impl_->fwd_inplace || !impl_->inv_inplace) {
    throw std::runtime_error("ComplexFft: FFTW could not plan size " + std::to_string(n));
  }
}

template <class T>
BasicComplexFft<T>::~BasicComplexFft() = default;
template <class T>
BasicComplexFft<T>::BasicComplexFft(BasicComplexFft&&) noexcept = default;
template <class T>
BasicComplexFft<T>& BasicComplexFft<T>::operator=(BasicComplexFft&&) noexcept = default;

template <class T>
bool BasicComplexFft<T>::forward(std::span<const std::complex<T>> in, std::span<std::complex<T>> out) const noexcept {
  if (!impl_ || in.size() < n_ || out.size() < n_) return false;
  return impl_->run(impl_->fwd, impl_->fwd_inplace, n_, in.data(), out.data());
}

template <class T>
bool BasicComplexFft<T>::inverse(std::span<const std::complex<T>> in, std::span<std::complex<T>> out) const noexcept {
  if (!impl_ || in.size() < n_ || out.size() < n_) return false;
  return impl_->run(impl_->inv, impl_->inv_inplace, n_, in.data(), out.data());
}

template class BasicRealFft<float>;
template class BasicRealFft<double>;
template class BasicComplexFft<float>;
template class BasicComplexFft<double>;

}  // namespace torsion::dsp
