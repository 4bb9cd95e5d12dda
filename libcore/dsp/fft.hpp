// SPDX-License-Identifier: Apache-2.0
#pragma once
// FFT plans made once and reused (FFTW 3).
//
// Planning: FFTW's planner is not thread-safe, so every plan in torsion is created and destroyed
// under fft_planner_mutex() (share it if you make FFTW plans elsewhere). Plans use FFTW_ESTIMATE,
// so start-up is fast and deterministic; wisdom imported with import_fft_wisdom() beforehand is
// used by the estimate planner when it covers the size. Plans are made in constructors only:
// nothing plans in a hot path.
//
// Execution: forward()/inverse() use FFTW's new-array execute, which is thread-safe, so one plan
// object may be shared by several threads, PROVIDED the buffers are SIMD-aligned (allocate them
// with AlignedVector). A misaligned buffer is still handled correctly, through scratch arrays
// owned by the plan object; that path is not thread-safe for a shared object (documented cost:
// one copy in, one copy out).
//
// Transforms are unnormalised, as FFTW's: inverse(forward(x)) == n * x.

#include <complex>
#include <cstddef>
#include <memory>
#include <mutex>
#include <new>
#include <span>
#include <string>
#include <vector>

namespace torsion::dsp {

// The mutex that serialises every FFTW planner call in the process.
std::mutex& fft_planner_mutex() noexcept;

// Imports FFTW wisdom (float and double) from `path` (fftw-wisdom format, e.g. from
// `fftwf-wisdom -n rof65536 ...`). Throws std::runtime_error naming the path when the file cannot
// be read or parsed. Call at start-up, before making plans.
void import_fft_wisdom(const std::string& path);

// Smallest n >= min_size of the form 2^a 3^b 5^c 7^d (sizes FFTW handles fastest).
std::size_t good_fft_size(std::size_t min_size) noexcept;

// Allocator returning fftw_malloc'd (SIMD-aligned) memory.
template <class T>
struct FftwAllocator {
  using value_type = T;
  FftwAllocator() noexcept = default;
  template <class U>
  FftwAllocator(const FftwAllocator<U>&) noexcept {}  // NOLINT: allocator rebind
  T* allocate(std::size_t n);
  void deallocate(T* p, std::size_t) noexcept;
  template <class U>
  bool operator==(const FftwAllocator<U>&) const noexcept { return true; }
};
void* fftw_aligned_alloc(std::size_t bytes);  // throws std::bad_alloc
void fftw_aligned_free(void* p) noexcept;
template <class T>
T* FftwAllocator<T>::allocate(std::size_t n) { return static_cast<T*>(fftw_aligned_alloc(n * sizeof(T))); }
template <class T>
void FftwAllocator<T>::deallocate(T* p, std::size_t) noexcept { fftw_aligned_free(p); }

template <class T>
using AlignedVector = std::vector<T, FftwAllocator<T>>;

// Real <-> half-complex transform of a fixed size n (T = float uses fftwf, T = double uses fftw).
// forward: n reals -> n/2+1 complex bins; inverse: n/2+1 bins -> n reals (unnormalised).
template <class T>
class BasicRealFft {
 public:
  // Throws std::invalid_argument if n < 2; std::runtime_error if FFTW cannot make the plan.
  explicit BasicRealFft(std::size_t n);
  ~BasicRealFft();
  BasicRealFft(const BasicRealFft&) = delete;
  BasicRealFft& operator=(const BasicRealFft&) = delete;
  BasicRealFft(BasicRealFft&&) noexcept;
  BasicRealFft& operator=(BasicRealFft&&) noexcept;

  std::size_t size() const noexcept { return n_; }
  std::size_t bins() const noexcept { return n_ / 2 + 1; }

  // in.size() must be size(), out.size() >= bins(); returns false (and does nothing) otherwise.
  // `in` is not modified.
  bool forward(std::span<const T> in, std::span<std::complex<T>> out) const noexcept;
  // in.size() >= bins(), out.size() >= size(). `in` is not modified (copied if needed:
  // FFTW's c2r destroys its input, so inverse() goes through the object's scratch and a shared
  // object must not run inverse() from two threads at once).
  bool inverse(std::span<const std::complex<T>> in, std::span<T> out) const noexcept;

 private:
  struct Impl;
  std::size_t n_ = 0;
  std::unique_ptr<Impl> impl_;
};

// Complex <-> complex transform of a fixed size n. forward: e^{-i...}, inverse: e^{+i...},
// unnormalised. In-place (in.data() == out.data()) is allowed.
template <class T>
class BasicComplexFft {
 public:
  explicit BasicComplexFft(std::size_t n);  // throws std::invalid_argument if n < 1
  ~BasicComplexFft();
  BasicComplexFft(const BasicComplexFft&) = delete;
  BasicComplexFft& operator=(const BasicComplexFft&) = delete;
  BasicComplexFft(BasicComplexFft&&) noexcept;
  BasicComplexFft& operator=(BasicComplexFft&&) noexcept;

  std::size_t size() const noexcept { return n_; }
  // in.size() >= size(), out.size() >= size(); the first size() elements are used.
  bool forward(std::span<const std::complex<T>> in, std::span<std::complex<T>> out) const noexcept;
  bool inverse(std::span<const std::complex<T>> in, std::span<std::complex<T>> out) const noexcept;

 private:
  struct Impl;
  std::size_t n_ = 0;
  std::unique_ptr<Impl> impl_;
};

using RealFft = BasicRealFft<float>;
using RealFftD = BasicRealFft<double>;
using ComplexFft = BasicComplexFft<float>;
using ComplexFftD = BasicComplexFft<double>;

extern template class BasicRealFft<float>;
extern template class BasicRealFft<double>;
extern template class BasicComplexFft<float>;
extern template class BasicComplexFft<double>;

}  // namespace torsion::dsp
