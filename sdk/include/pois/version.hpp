// SDK version and the ABI tag that host and plugins must share.
#pragma once

#include <Eigen/Core>
#include <string>

#define POIS_VERSION_MAJOR 0
#define POIS_VERSION_MINOR 1
#define POIS_VERSION_PATCH 0
#define POIS_VERSION_STRING "0.1.0"
// Bumped whenever an SDK interface, struct layout or the registration record changes.
#define POIS_SDK_ABI 7

#define POIS_STRINGIFY_IMPL(x) #x
#define POIS_STRINGIFY(x) POIS_STRINGIFY_IMPL(x)

namespace pois {

// "key=value;..." describing everything that must agree for host and plugin to share
// objects: SDK interfaces, compiler ABI, standard library ABI and Eigen's memory layout.
// Inline so each side computes it with its own compile settings.
inline std::string abi_tag() {
  std::string tag = "sdk=" POIS_STRINGIFY(POIS_SDK_ABI);
#if defined(__clang__)
  tag += ";compiler=clang-" POIS_STRINGIFY(__clang_major__);
#elif defined(__GNUC__)
  tag += ";compiler=gcc-" POIS_STRINGIFY(__GNUC__);
#else
  tag += ";compiler=unknown";
#endif
#if defined(_GLIBCXX_RELEASE)
  tag += ";libstdc++=" POIS_STRINGIFY(_GLIBCXX_RELEASE);
  tag += ";cxx11-abi=" POIS_STRINGIFY(_GLIBCXX_USE_CXX11_ABI);
#elif defined(_LIBCPP_VERSION)
  tag += ";libc++=" POIS_STRINGIFY(_LIBCPP_ABI_VERSION);
#endif
  tag += ";eigen=" POIS_STRINGIFY(EIGEN_WORLD_VERSION) "." POIS_STRINGIFY(EIGEN_MAJOR_VERSION);
  tag += ";eigen-align=" + std::to_string(EIGEN_MAX_ALIGN_BYTES) + "/" +
         std::to_string(EIGEN_MAX_STATIC_ALIGN_BYTES);
  tag += ";eigen-index=" + std::to_string(sizeof(Eigen::Index));
  // The vector instruction set Eigen uses (set by -march / -m flags): it fixes the packet
  // width, hence the alignment and layout of fixed-size vectorizable types.
#if defined(EIGEN_DONT_VECTORIZE) || !defined(EIGEN_VECTORIZE)
  tag += ";eigen-simd=none";
#elif defined(EIGEN_VECTORIZE_AVX512)
  tag += ";eigen-simd=avx512";
#elif defined(EIGEN_VECTORIZE_AVX)
  tag += ";eigen-simd=avx";
#elif defined(EIGEN_VECTORIZE_SSE2)
  tag += ";eigen-simd=sse2";
#elif defined(EIGEN_VECTORIZE_NEON)
  tag += ";eigen-simd=neon";
#else
  tag += ";eigen-simd=other";
#endif
  return tag;
}

}  // namespace pois
