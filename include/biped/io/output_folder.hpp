#pragma once
// Which command an output folder belongs to. A folder holds one kind of output:
// a run (biped run, walk, reproduce, mc --sample), a campaign (biped mc,
// mc-merge), a tuning (biped tune), a comparison (biped compare) or a gait
// design (biped design). A command
// reuses a folder of its own kind (replacing what that kind wrote there) and
// refuses, before anything is computed or removed, a folder of another kind or
// one holding an unfinished campaign or tuning, naming what the folder holds
// and the command it belongs to. The kind and the writing command are recorded
// in the folder's manifest (io/output.hpp); folders written before that are
// recognised by their files (resume.json's format, benchmark.json, summary.json).
#include <filesystem>
#include <stdexcept>
#include <string>

namespace biped::io {

enum class FolderKind { Run, Campaign, Tune, Compare, Design };
const char* to_string(FolderKind k);  // "run", "campaign", "tune", "compare", "design": the manifest's "kind"

struct FolderOwner {
  bool ours = false;  // the folder holds outputs of a biped command
  FolderKind kind = FolderKind::Run;
  std::string command;              // "biped mc", as recorded or recognised
  std::string unfinished;           // an interrupted campaign or tuning: why ("status interrupted", "no summary.json")
  std::string description() const;  // "an unfinished Monte Carlo campaign (status interrupted) written by biped mc"
};

// What dir holds (nothing of ours when it does not exist). Never throws for a
// folder's contents: an unreadable file counts as what its name says.
FolderOwner folder_owner(const std::filesystem::path& dir);

// The folder is another command's, or it holds an unfinished campaign or tuning
// that a new run would replace (exit 2: the --out argument is the problem).
class FolderClaimError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// prepare_output_dir(dir), then the ownership check above (FolderClaimError), then
// dir's manifest records kind and command. `command` is the claiming command
// ("biped mc"); `option` how the folder was given ("--out", "--resume").
void claim_output_dir(const std::filesystem::path& dir, FolderKind kind, const std::string& command,
                      const std::string& option = "--out");

// A command that reads a folder (`biped mc --resume DIR`, `biped tune --resume
// DIR`, `biped plot DIR`, `biped animate DIR`): dir must exist and must not hold
// another kind's outputs. Throws FolderClaimError naming what dir holds instead
// and the command that continues it; `what` is how the message starts
// ("--resume DIR", "plot: DIR").
void require_folder_kind(const std::filesystem::path& dir, FolderKind kind, const std::string& command,
                         const std::string& what);

}  // namespace biped::io
