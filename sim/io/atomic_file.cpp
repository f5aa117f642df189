#include "sim/io/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <stdexcept>

namespace vslsph {

namespace {

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0 || name[0] == 0) return "host";
  for (char* c = name; *c; ++c)
    if (*c == '/' || *c == '-') *c = '_';  // '-' separates the pid
  return name;
}

// Removes "<name>.tmp-<this host>-<pid>" files in `dir` whose process no longer
// runs (kill(pid, 0) fails with ESRCH). Once per folder and process.
void remove_stale_temporaries(const std::filesystem::path& dir, const std::string& marker) {
  static std::mutex mutex;
  static std::set<std::string> swept;
  std::lock_guard<std::mutex> lock(mutex);
  if (!swept.insert(dir.string()).second) return;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::size_t at = name.rfind(marker);
    if (at == std::string::npos) continue;
    const std::string pid_text = name.substr(at + marker.size());
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
    if (pid <= 0 || pid == long(::getpid())) continue;
    if (::kill(pid_t(pid), 0) != 0 && errno == ESRCH) {
      std::error_code remove_ec;
      std::filesystem::remove(it->path(), remove_ec);
    }
  }
}

}  // namespace

std::string temporary_path(const std::string& path) {
  const std::filesystem::path p(path);
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  if (p.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw std::runtime_error(dir.string() + ": cannot create the output folder: " + ec.message());
  }
  static const std::string marker = ".tmp-" + host_name() + "-";
  remove_stale_temporaries(dir, marker);
  return path + marker + std::to_string(::getpid());
}

void commit_temporary(const std::string& temporary, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    throw std::runtime_error(path + ": cannot move the finished file into place: " + ec.message());
  }
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = temporary_path(path);
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      const int error = errno;  // std::ofstream leaves open(2)'s errno
      const std::filesystem::path p(path);
      throw std::runtime_error(path + ": cannot create a file in the folder " +
                               (p.has_parent_path() ? p.parent_path().string() : std::string(".")) + " (" + tmp +
                               "): " + (error ? std::strerror(error) : "cannot open"));
    }
    try {
      write(out);
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed (disk full?)");
    }
  }
  commit_temporary(tmp, path);
}

}  // namespace vslsph
