#pragma once
// How every output file is committed: written under `<path>.tmp`, each status
// checked through close, fsync'ed, then renamed over `<path>` (and the folder
// fsync'ed), so `<path>` is always the previous complete file or the new
// complete one. A failed write removes its temporary file, leaves the old file
// alone and throws OutputError naming the file and the cause ("No space left
// on device").
//
// Fault injection (tests): KSPH_FAIL_WRITE=<kind>:<n> makes the n-th write of
// that kind (snapshot, xdmf, diagnostics, summary, profile; counted from 1 in this
// process) fail with ENOSPC after its temporary file has been partly written.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>

namespace ksph {

struct OutputError : std::runtime_error {
  // every_rank: a file all ranks wrote together failed, and every rank knows
  // (rank 0 reports it); otherwise perhaps this process alone saw it.
  explicit OutputError(const std::string& what, bool every_rank = false)
      : std::runtime_error(what), every_rank(every_rank) {}
  bool every_rank;
};

// The cause of a failed write, when the system said one.
inline std::string errno_text(int e) { return e != 0 ? std::string(": ") + std::strerror(e) : std::string(); }

// Throws OutputError(ENOSPC) when KSPH_FAIL_WRITE selects this write of `kind`.
inline void injected_fault(const std::string& kind, const std::string& file) {
  static const std::string spec = [] {
    const char* s = std::getenv("KSPH_FAIL_WRITE");
    return std::string(s ? s : "");
  }();
  static std::map<std::string, long> count;
  if (spec.empty()) return;
  const auto colon = spec.find(':');
  if (spec.compare(0, colon, kind) != 0) return;
  const long n = colon == std::string::npos ? 1 : std::atol(spec.c_str() + colon + 1);
  if (++count[kind] == n) {
    errno = ENOSPC;
    throw OutputError("cannot write " + file + errno_text(ENOSPC) + " (injected by KSPH_FAIL_WRITE=" + spec +
                      ")");
  }
}

// fsync a file (or a folder) by path.
inline bool sync_path(const std::string& path, bool directory = false) {
  const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) return false;
  const bool ok =
      ::fsync(fd) == 0 || (directory && errno == EINVAL);  // some file systems cannot sync folders
  const int e = errno;
  ::close(fd);
  errno = e;
  return ok;
}

// Commits a complete temporary file: fsync, rename over `path`, fsync the folder.
inline void commit_file(const std::string& tmp, const std::string& path) {
  if (!sync_path(tmp)) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw OutputError("cannot write " + path + ": fsync failed" + errno_text(e));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw OutputError("cannot rename " + tmp + " to " + path + errno_text(e));
  }
  const auto dir = std::filesystem::path(path).parent_path();
  sync_path(dir.empty() ? "." : dir.string(), true);
}

// Writes `text` to `path` atomically (see above); `kind` names it for KSPH_FAIL_WRITE.
inline void write_file_atomically(const std::string& path, const std::string& text, const std::string& kind) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw OutputError("cannot create " + tmp + errno_text(errno));
  auto check = [&](bool ok, const char* what) {
    if (!ok) throw OutputError("cannot write " + path + ": " + what + errno_text(errno));
  };
  try {  // every failure below closes and removes the temporary file
    const std::size_t half = text.size() / 2;
    check(std::fwrite(text.data(), 1, half, f) == half, "write failed");
    injected_fault(kind, path);
    check(std::fwrite(text.data() + half, 1, text.size() - half, f) == text.size() - half, "write failed");
    check(std::fflush(f) == 0, "flush failed");
    const int closed = std::fclose(f);
    f = nullptr;
    check(closed == 0, "close failed");
  } catch (const OutputError&) {
    if (f) std::fclose(f);
    std::remove(tmp.c_str());
    throw;
  }
  commit_file(tmp, path);
}

}  // namespace ksph
