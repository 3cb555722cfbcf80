#include "core/util/text_file.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/util/error.h"

namespace blendmap::core {

void requireRegularFile(const std::string& path, const std::string& what) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    const int e = errno;
    if (e == ENOENT || e == ENOTDIR) throw Error(path + ": " + what + " not found (check the path)");
    if (e == ELOOP)
      throw Error(path + ": cannot read the " + what +
                  ": too many levels of symbolic links (a symlink that points at itself?)");
    throw Error(path + ": cannot read the " + what + ": " + std::strerror(e));
  }
  if (S_ISDIR(st.st_mode)) throw Error(path + ": is a folder, expected a " + what + " file");
  if (!S_ISREG(st.st_mode))
    throw Error(path + ": is not a regular file (a FIFO, device or socket cannot be read as a " + what +
                "); give a file");
}

std::string readTextFile(const std::string& path, const std::string& what) {
  requireRegularFile(path, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open " + what + ": " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> splitFields(std::string_view line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    char c = line[i];
    if (c == '"') {
      if (quoted && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else {
        quoted = !quoted;
      }
    } else if (c == sep && !quoted) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  for (auto& f : out) {
    size_t b = 0, e = f.size();
    while (b < e && std::isspace(static_cast<unsigned char>(f[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(f[e - 1]))) --e;
    f = f.substr(b, e - b);
  }
  return out;
}

bool parseDouble(std::string_view field, double& out) {
  if (field.empty()) return false;
  std::string tmp(field);
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(tmp.c_str(), &end);
  if (end != tmp.c_str() + tmp.size() || errno == ERANGE || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool parseInt(std::string_view field, long& out) {
  if (field.empty()) return false;
  std::string tmp(field);
  char* end = nullptr;
  errno = 0;
  long v = std::strtol(tmp.c_str(), &end, 10);
  if (end != tmp.c_str() + tmp.size() || errno == ERANGE) return false;
  out = v;
  return true;
}

std::string toLower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string fileStem(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

std::string fileExtension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  if (!e.empty() && e[0] == '.') e = e.substr(1);
  return toLower(e);
}

}  // namespace blendmap::core
