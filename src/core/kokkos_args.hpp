#pragma once
// Kokkos' thread-count flag changed name: Kokkos before 3.7 reads
// --kokkos-threads=N, Kokkos from 3.7 reads --kokkos-num-threads=N (and 4.x
// rejects the old spelling). ksph accepts either spelling on every program and
// hands Kokkos the one the linked version reads.
#include <Kokkos_Core.hpp>
#include <string>
#include <vector>

namespace ksph {

class KokkosArgs {
 public:
  KokkosArgs(int argc, char** argv) {
#if KOKKOS_VERSION >= 30700
    const std::string from = "--kokkos-threads=", to = "--kokkos-num-threads=";
#else
    const std::string from = "--kokkos-num-threads=", to = "--kokkos-threads=";
#endif
    for (int a = 0; a < argc; ++a) {
      std::string s = argv[a];
      if (s.rfind(from, 0) == 0) s = to + s.substr(from.size());
      store_.push_back(s);
    }
    for (auto& s : store_) ptrs_.push_back(s.data());
    ptrs_.push_back(nullptr);
    argc_ = argc;
  }
  KokkosArgs(const KokkosArgs&) = delete;
  KokkosArgs& operator=(const KokkosArgs&) = delete;

  int& argc() { return argc_; }
  char** argv() { return ptrs_.data(); }

 private:
  std::vector<std::string> store_;
  std::vector<char*> ptrs_;
  int argc_ = 0;
};

}  // namespace ksph
