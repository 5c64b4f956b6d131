#pragma once
// The output policy shared by every command that writes a folder (sim, synth, fit):
//
// 1. claim() before any work: the target is resolved (a trailing slash, `.`, symlinks),
//    locked against a second icarus run, and checked. An existing target is replaced
//    only when it is provably an earlier icarus output: it holds the marker file
//    `.icarus-output.json` and nothing the marker does not list (so a file a user put
//    there is never deleted). A regular file, a symlink, the current folder or one of
//    its ancestors, or a folder of someone else's is refused (OutputError, exit 2).
// 2. publish(): every file is written into a temporary sibling `.NAME.icarus-tmp-PID`,
//    flushed to disk with the marker, and swapped in with one renameat2 call
//    (RENAME_NOREPLACE for a new target, RENAME_EXCHANGE for a replacement), so the
//    target is at every instant either the old complete output or the new one.
// 3. SIGINT, SIGTERM and SIGHUP remove the temporary folder and the lock before the
//    process ends; temporary folders of killed runs (SIGKILL, power loss) are swept by
//    the next run into the same target.
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace icarus::fit {

// A refused output target or a failed write; the message names the path.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using FileList = std::vector<std::pair<std::string, std::string>>;  // relative path -> content
// A file made in pieces, never held whole (a long trajectory.csv, issue 31): `make`
// hands each piece to the sink, in order, as it is made.
using Sink = std::function<void(std::string_view)>;
using StreamedFiles = std::vector<std::pair<std::string, std::function<void(const Sink&)>>>;

// The marker's name inside every folder icarus writes.
inline constexpr const char* output_marker = ".icarus-output.json";

class OutputTarget {
 public:
  // Checks and locks dir for `command` (sim, synth, fit); throws OutputError.
  static OutputTarget claim(const std::string& dir, std::string_view command);
  OutputTarget(OutputTarget&&) noexcept;
  OutputTarget& operator=(OutputTarget&&) noexcept;
  ~OutputTarget();  // releases the lock; removes the temporary folder if still there

  // Writes files and swaps them in atomically; throws OutputError (the target is then
  // unchanged). Relative paths must be plain names joined by '/'.
  void publish(const FileList& files, const StreamedFiles& streamed = {});
  const std::string& path() const;

  struct State;

 private:
  explicit OutputTarget(std::unique_ptr<State> s);
  std::unique_ptr<State> s_;
};

// One call: claim and publish (for callers that have everything in hand already).
void write_folder_atomic(const std::string& dir, const FileList& files, std::string_view command);

// The files of an earlier icarus output folder and their contents: those its marker
// lists (a folder from before the marker: every file in it). For a command that
// rewrites an output in place (`icarus report` adds the report to a fit folder): read
// after claim(), then publish the list with the changes. Throws OutputError.
FileList read_output_files(const std::string& dir);

// Writes one file atomically (a temporary sibling, flushed, then renamed over path).
// An existing path is replaced only when replaceable(its content) says so; otherwise
// OutputError names the path and why_kept.
void write_file_atomic(const std::string& path, const std::string& content,
                       bool (*replaceable)(const std::string& existing), const std::string& why_kept);

// True when s may be used as one path component taken from input (a record id, a test
// name): 1 to 100 of [A-Za-z0-9._-], not starting with '.' or '-'. why gets the reason.
bool is_plain_name(std::string_view s, std::string* why = nullptr);

// Test hook for the fault-injection tests: when the environment variable
// ICARUS_FAULT_AT names a publish step (see files.cpp), the process raises the signal
// ICARUS_FAULT_SIGNAL (default SIGKILL) at that step. Never set in normal use.
}  // namespace icarus::fit
