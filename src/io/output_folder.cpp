#include "biped/io/output_folder.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "biped/io/output.hpp"

namespace biped::io {

namespace fs = std::filesystem;

namespace {

struct KindInfo {
  FolderKind kind;
  const char* name;    // the manifest's "kind"
  const char* what;    // "a Monte Carlo campaign"
  const char* resume;  // the command that continues an unfinished one ("" when none)
};
constexpr KindInfo kKinds[] = {
    {FolderKind::Run, "run", "a run's outputs", ""},
    {FolderKind::Campaign, "campaign", "a Monte Carlo campaign", "biped mc --resume"},
    {FolderKind::Tune, "tune", "a tuning run", "biped tune --resume"},
    {FolderKind::Compare, "compare", "a comparison", ""},
    {FolderKind::Design, "design", "a gait design", ""},
};
const KindInfo& info(FolderKind k) { return kKinds[static_cast<int>(k)]; }

// A small JSON file of the folder, or nothing (missing, not a regular file, too big, not JSON).
std::optional<nlohmann::json> small_json(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::status(p, ec)) || fs::file_size(p, ec) > (1u << 20)) return std::nullopt;
  std::ifstream in(p, std::ios::binary);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

bool present(const fs::path& p) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(p, ec));
}

std::string string_at(const std::optional<nlohmann::json>& j, const char* section, const char* key) {
  if (!j || !j->is_object() || !j->contains(section) || !(*j)[section].is_object()) return "";
  const auto& s = (*j)[section];
  return s.contains(key) && s[key].is_string() ? s[key].get<std::string>() : "";
}

// An interrupted campaign or tuning: resume.json is there and summary.json does
// not say the run ended ("complete", or "converged" for a tuning).
std::string unfinished_status(const fs::path& dir, FolderKind kind) {
  if (kind != FolderKind::Campaign && kind != FolderKind::Tune) return "";
  if (!present(dir / "resume.json")) return "";  // a merged campaign: nothing to continue
  if (!present(dir / "summary.json")) return "no summary.json";
  const auto summary = small_json(dir / "summary.json");
  if (!summary) return "summary.json unreadable";
  const std::string status = string_at(summary, kind == FolderKind::Campaign ? "campaign" : "tune", "status");
  if (status == "complete" || (kind == FolderKind::Tune && status == "converged")) return "";
  return status.empty() ? "summary.json without a status" : "status " + status;
}

}  // namespace

const char* to_string(FolderKind k) { return info(k).name; }

std::string FolderOwner::description() const {
  if (!ours) return "no outputs of biped";
  std::string what = info(kind).what;
  if (!unfinished.empty()) what = fmt::format("an unfinished {} ({})", what.substr(what.find(' ') + 1), unfinished);
  return command.empty() ? what : what + " written by " + command;
}

FolderOwner folder_owner(const fs::path& dir) {
  FolderOwner o;
  std::error_code ec;
  if (!fs::is_directory(fs::status(dir, ec))) return o;
  const Manifest m = read_manifest(dir);
  bool known = false;
  for (const auto& k : kKinds)
    if (m.kind == k.name) o.kind = k.kind, known = true;
  if (known) {
    o.ours = true;
    o.command = m.command;
  } else if (const auto resume = small_json(dir / "resume.json");
             resume && resume->is_object() && resume->contains("format") && (*resume)["format"].is_string()) {
    const std::string format = (*resume)["format"].get<std::string>();
    if (format.rfind("biped mc resume", 0) == 0)
      o = {true, FolderKind::Campaign, "biped mc", ""};
    else if (format.rfind("biped tune resume", 0) == 0)
      o = {true, FolderKind::Tune, "biped tune", ""};
  }
  if (!o.ours && present(dir / "benchmark.json")) o = {true, FolderKind::Compare, "biped compare", ""};
  if (!o.ours && present(dir / "summary.json")) {
    const auto summary = small_json(dir / "summary.json");
    const bool is_object = summary && summary->is_object();
    if (is_object && summary->contains("tune"))
      o = {true, FolderKind::Tune, "biped tune", ""};
    else if (is_object && summary->contains("campaign"))
      o = {true, FolderKind::Campaign, "", ""};
    else
      o = {true, FolderKind::Run, "", ""};
  }
  if (!o.ours && m.present) o = {true, FolderKind::Run, "", ""};
  if (o.ours) o.unfinished = unfinished_status(dir, o.kind);
  return o;
}

void claim_output_dir(const fs::path& dir, FolderKind kind, const std::string& command, const std::string& option) {
  prepare_output_dir(dir);
  const FolderOwner o = folder_owner(dir);
  const std::string shown = display_path(dir);
  if (o.ours && o.kind != kind)
    throw FolderClaimError(fmt::format(
        "{} {}: holds {}{}; {} writes {} and does not remove another command's outputs: choose another {} folder",
        option, shown, o.description(),
        o.unfinished.empty() || !*info(o.kind).resume
            ? ""
            : fmt::format(" (continue it with `{} {}`)", info(o.kind).resume, shown),
        command, info(kind).what, option));
  if (o.ours && !o.unfinished.empty())
    throw FolderClaimError(fmt::format("{} {}: holds {}: continue it with `{} {}`, or choose another {} folder", option,
                                       shown, o.description(), info(o.kind).resume, shown, option));
  Manifest m = read_manifest(dir);
  m.kind = info(kind).name;
  m.command = command;
  write_manifest(dir, m);
}

void require_folder_kind(const fs::path& dir, FolderKind kind, const std::string& command, const std::string& what) {
  const std::string shown = display_path(dir);
  std::error_code ec;
  if (!fs::is_directory(fs::status(dir, ec)))
    throw FolderClaimError(fmt::format("{}: {}", what, present(dir) ? "not a folder" : "no such folder"));
  const FolderOwner o = folder_owner(dir);
  if (!o.ours || o.kind == kind) return;
  // The command that continues it, for an unfinished one or when a continuation was asked for.
  const char* resume = info(o.kind).resume;
  const bool hint = *resume && (!o.unfinished.empty() || command.ends_with("--resume"));
  throw FolderClaimError(fmt::format("{}: holds {}, not {}{}", what, o.description(), info(kind).what,
                                     hint ? fmt::format(": continue it with `{} {}`", resume, shown)
                                          : fmt::format(": nothing there for `{}`", command)));
}

}  // namespace biped::io
