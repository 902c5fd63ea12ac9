#pragma once
// Writing output files so that a file under its final name is always complete,
// and every failure is one clear line naming the path and the cause.
//
//  - write_file_atomic(): the content goes to a temporary file beside the target,
//    is flushed and fsync'ed, then renamed over the target (atomic on POSIX). On
//    any failure (no permission, a full disk, a file-size limit) the temporary
//    file is removed and OutputError names the target and errno's text.
//  - prepare_output_dir(): called before any computing, so a folder that cannot
//    be created or written fails at once rather than after a long campaign.
//  - start_outputs() / record_outputs(): each output folder lists the files
//    biped wrote into it (DIR/.biped-outputs.json), so that a new run into the
//    same folder first removes what the previous run left and will not rewrite
//    (a run with fewer controllers must not leave the old CSVs and figures for
//    `biped plot` to pick up), and never a file biped did not write.
//  - json_text(): JSON as text even when a string holds bytes that are not UTF-8
//    (a file name from the command line): such bytes become U+FFFD instead of an
//    exception after all the computing.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace biped::io {

// An output path could not be created or written. what(): "PATH: what failed (cause)".
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::filesystem::path& path, const std::string& what, int err = 0);
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A path as it appears in a message: printed as is when it is plain text, else
// quoted with C escapes (a newline or a control byte in a hostile name must not
// forge a second line of output).
std::string display_path(const std::filesystem::path& p);

// Writes content to path atomically (see above). Throws OutputError.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

// Creates dir (and its parents) if needed and checks that it is a writable
// directory. Throws OutputError naming the first path that fails and why.
void prepare_output_dir(const std::filesystem::path& dir);

// The manifest of an output folder: {"kind", "command", "files": [paths relative
// to the folder]}; kind and command say which command wrote the folder
// (io/output_folder.hpp), empty in folders written before they were recorded.
inline constexpr const char* kManifestName = ".biped-outputs.json";
struct Manifest {
  bool present = false;  // dir holds a manifest biped can read
  std::string kind, command;
  std::vector<std::string> files;
};
Manifest read_manifest(const std::filesystem::path& dir);
void write_manifest(const std::filesystem::path& dir, const Manifest& m);

// Before a run writes into `dir` (already prepared): removes the files that
// dir's manifest lists and `will_write` does not name, and the previous
// summary.json (so a rerun stopped before its summary is never taken for a
// complete run), then records `will_write` as dir's files. An entry ending in
// '/' is a sub-folder with a manifest of its own, emptied the same way and
// removed when nothing else is left in it. Throws OutputError.
void start_outputs(const std::filesystem::path& dir, const std::vector<std::string>& will_write);

// Adds `files` (relative to dir) to dir's manifest, before they are written.
// With a non-empty `scope` (a sub-folder such as "figures/"), the recorded
// files under it that `files` does not name are removed first: redrawing the
// figures replaces the previous set. Throws OutputError.
void record_outputs(const std::filesystem::path& dir, const std::vector<std::string>& files,
                    const std::string& scope = "");

// j.dump(indent) with invalid UTF-8 replaced by U+FFFD (never throws for that).
std::string json_text(const nlohmann::ordered_json& j, int indent = 2);

}  // namespace biped::io
