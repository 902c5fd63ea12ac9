#include "biped/io/output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <system_error>

namespace biped::io {

namespace fs = std::filesystem;

namespace {

std::string with_cause(const std::string& what, int err) {
  return err ? fmt::format("{} ({})", what, std::strerror(err)) : what;
}

// Whether s is valid UTF-8 without control characters (so it prints as itself).
bool plain_text(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) return false;
    if (c < 0x80) {
      ++i;
      continue;
    }
    const int n = c >= 0xc2 && c < 0xe0 ? 1 : c >= 0xe0 && c < 0xf0 ? 2 : c >= 0xf0 && c <= 0xf4 ? 3 : -1;
    if (n < 0) return false;
    for (int k = 1; k <= n; ++k) {
      if (i + static_cast<std::size_t>(k) >= s.size()) return false;
      const auto d = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      if ((d & 0xc0) != 0x80) return false;
    }
    i += static_cast<std::size_t>(n) + 1;
  }
  return true;
}

std::atomic<unsigned> g_tmp_counter{0};

}  // namespace

OutputError::OutputError(const fs::path& path, const std::string& what, int err)
    : std::runtime_error(display_path(path) + ": " + with_cause(what, err)), path_(path) {}

std::string display_path(const fs::path& p) {
  const std::string s = p.string();
  if (plain_text(s) && !s.empty()) return s;
  std::string o = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\')
      o += fmt::format("\\{}", ch);
    else if (c == '\n')
      o += "\\n";
    else if (c == '\t')
      o += "\\t";
    else if (c < 0x20 || c >= 0x7f)
      o += fmt::format("\\x{:02x}", c);
    else
      o += ch;
  }
  return o + "\"";
}

void write_file_atomic(const fs::path& path, const std::string& content) {
  fs::path tmp = path;
  tmp += fmt::format(".tmp.{}.{}", ::getpid(), g_tmp_counter.fetch_add(1));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(path, "cannot create", errno);
  auto fail = [&](const char* what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw OutputError(path, what, err);
  };
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", errno);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw OutputError(path, "cannot write", err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw OutputError(path, "cannot write", err);
  }
}

void prepare_output_dir(const fs::path& dir) {
  if (dir.empty()) throw OutputError(dir, "empty output directory name");
  std::error_code ec;
  const auto st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st)) throw OutputError(dir, "exists and is not a directory");
  if (!fs::exists(st)) {
    // Find the first component that exists, so the message names what is in the way.
    for (fs::path p = dir.parent_path(); !p.empty(); p = p.parent_path()) {
      const auto ps = fs::status(p, ec);
      if (fs::exists(ps)) {
        if (!fs::is_directory(ps))
          throw OutputError(p, "is not a directory (in the output path " + display_path(dir) + ")");
        break;
      }
      if (p == p.parent_path()) break;
    }
    fs::create_directories(dir, ec);
    if (ec) throw OutputError(dir, "cannot create the output directory", ec.value());
  }
  // Writable? Create and remove a probe file (catches a read-only file system and
  // permissions, which access() does not for root).
  const fs::path probe = dir / fmt::format(".biped-probe.{}.{}", ::getpid(), g_tmp_counter.fetch_add(1));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(dir, "cannot write to the output directory", errno);
  ::close(fd);
  ::unlink(probe.c_str());
}

namespace {

// Whether a manifest entry names something inside its folder (the manifest is
// read from disk: "../x" or "/x" must never be removed).
bool inside_folder(const std::string& rel) {
  if (rel.empty() || rel.front() == '/') return false;
  for (const auto& part : fs::path(rel))
    if (part == "..") return false;
  return true;
}

}  // namespace

Manifest read_manifest(const fs::path& dir) {
  Manifest m;
  const fs::path path = dir / kManifestName;
  std::error_code ec;
  // A manifest is small; anything else under its name is not biped's.
  if (!fs::is_regular_file(fs::symlink_status(path, ec)) || fs::file_size(path, ec) > (16u << 20)) return m;
  std::ifstream in(path, std::ios::binary);
  if (!in) return m;
  try {
    const auto j = nlohmann::json::parse(in);
    for (const auto& f : j.at("files"))
      if (f.is_string() && inside_folder(f.get<std::string>())) m.files.push_back(f.get<std::string>());
    if (j.contains("kind") && j["kind"].is_string()) m.kind = j["kind"].get<std::string>();
    if (j.contains("command") && j["command"].is_string()) m.command = j["command"].get<std::string>();
    m.present = true;
  } catch (const nlohmann::json::exception&) {
    return Manifest{};  // not biped's manifest: nothing is known to be biped's
  }
  return m;
}

void write_manifest(const fs::path& dir, const Manifest& m) {
  nlohmann::ordered_json j;
  j["about"] = "the files biped wrote into this folder; a new run here removes those it does not rewrite";
  if (!m.kind.empty()) j["kind"] = m.kind;
  if (!m.command.empty()) j["command"] = m.command;
  j["files"] = m.files;
  write_file_atomic(dir / kManifestName, json_text(j) + "\n");
}

namespace {

void append_new(std::vector<std::string>& to, const std::string& f) {
  if (std::find(to.begin(), to.end(), f) == to.end()) to.push_back(f);
}

void remove_output(const fs::path& dir, const std::string& rel);

// A sub-folder entry ("before/"): its own manifest's files, its manifest, then
// the folder itself when that left it empty.
void remove_subfolder(const fs::path& sub) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(sub, ec))) return;
  for (const auto& f : read_manifest(sub).files) remove_output(sub, f);
  fs::remove(sub / kManifestName, ec);
  ::rmdir(sub.c_str());  // fails, as it should, when anything else is in it
}

void remove_output(const fs::path& dir, const std::string& rel) {
  if (rel.back() == '/') return remove_subfolder(dir / rel.substr(0, rel.size() - 1));
  const fs::path p = dir / rel;
  std::error_code ec;
  const auto st = fs::symlink_status(p, ec);
  if (!fs::exists(st) || fs::is_directory(st)) return;
  if (!fs::remove(p, ec) && ec) throw OutputError(p, "cannot remove the previous run's file", ec.value());
  // Folders the entry created (figures/) go when it leaves them empty.
  for (fs::path q = fs::path(rel).parent_path(); !q.empty(); q = q.parent_path())
    if (::rmdir((dir / q).c_str()) != 0) break;
}

}  // namespace

void start_outputs(const fs::path& dir, const std::vector<std::string>& will_write) {
  const std::set<std::string> keep(will_write.begin(), will_write.end());
  Manifest m = read_manifest(dir);
  for (const auto& f : m.files)
    if (!keep.count(f) || f == "summary.json") remove_output(dir, f);
  m.files.clear();
  for (const auto& f : will_write) append_new(m.files, f);
  write_manifest(dir, m);
}

void record_outputs(const fs::path& dir, const std::vector<std::string>& files, const std::string& scope) {
  const std::set<std::string> adding(files.begin(), files.end());
  Manifest m = read_manifest(dir);
  std::vector<std::string> next;
  for (const auto& f : m.files) {
    if (!scope.empty() && f.starts_with(scope) && !adding.count(f)) {
      remove_output(dir, f);
      continue;
    }
    append_new(next, f);
  }
  for (const auto& f : files) append_new(next, f);
  m.files = std::move(next);
  write_manifest(dir, m);
}

std::string json_text(const nlohmann::ordered_json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace biped::io
