#include "fit/files.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>  // renameat2 (glibc >= 2.28)
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace icarus::fit {

namespace fs = std::filesystem;

namespace {

// ---- signal-time cleanup ---------------------------------------------------------
// Paths created by a claim or a publish, removed in reverse order by the handler with
// unlink/rmdir only (async-signal-safe). A slot is a strdup'ed string or null.
constexpr int max_cleanup_slots = 16384;
std::atomic<char*> g_cleanup[max_cleanup_slots];
std::atomic<int> g_cleanup_used{0};
std::atomic<int> g_active_targets{0};

void cleanup_handler(int sig) {
  const int n = std::min(g_cleanup_used.load(), max_cleanup_slots);
  for (int i = n - 1; i >= 0; --i) {
    char* p = g_cleanup[i].load();
    if (p && ::unlink(p) != 0) ::rmdir(p);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void install_handlers_once() {
  static std::atomic<bool> done{false};
  if (done.exchange(true)) return;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0) continue;
    if (old.sa_handler != SIG_DFL) continue;  // the program has its own: leave it
    struct sigaction sa {};
    sa.sa_handler = cleanup_handler;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

int register_cleanup(const fs::path& p) {
  const int i = g_cleanup_used.fetch_add(1);
  if (i >= max_cleanup_slots) return -1;  // full: the next run's sweep removes it
  g_cleanup[i].store(::strdup(p.c_str()));
  return i;
}

void forget_cleanup(std::vector<int>& slots) {
  for (int i : slots)
    if (i >= 0) std::free(g_cleanup[i].exchange(nullptr));
  slots.clear();
}

// ---- fault injection (tests only) ------------------------------------------------
// ICARUS_FAULT_AT=<step> raises ICARUS_FAULT_SIGNAL (a number, default SIGKILL) when
// publish() reaches that step: tmp-created, file-<i> (after the i-th file, 0-based),
// marker, before-swap, after-swap, done.
void fault_point(const std::string& step) {
  const char* at = std::getenv("ICARUS_FAULT_AT");
  if (!at || step != at) return;
  const char* sig = std::getenv("ICARUS_FAULT_SIGNAL");
  ::raise(sig ? std::atoi(sig) : SIGKILL);
}

std::string errno_text(int e) { return std::strerror(e); }

void write_all(int fd, std::string_view content, const fs::path& p) {
  std::size_t off = 0;
  while (off < content.size()) {
    const ssize_t w = ::write(fd, content.data() + off, content.size() - off);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw OutputError(fmt::format("{}: write failed: {}", p.string(), errno_text(errno)));
    }
    off += static_cast<std::size_t>(w);
  }
}

void fsync_path(const fs::path& p, bool directory) {
  const int fd = ::open(p.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

bool file_contains(const fs::path& p, const std::string& needle) {
  std::ifstream in(p, std::ios::binary);
  std::string head(65536, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find(needle) != std::string::npos;
}

// An output of an icarus from before the marker: exactly the files that command
// writes, and the one that proves who wrote it (summary.json's program name, fit.json's
// schema, record.yaml's synth provenance). Anything more and it is not replaced.
bool is_legacy_output(const fs::path& target, const std::vector<std::string>& entries, const std::string& command) {
  auto all_in = [&](const std::set<std::string>& names, bool per_test_folders) {
    for (const auto& e : entries) {
      const fs::path p(e);
      const auto depth = std::distance(p.begin(), p.end());
      if (depth == 1 && names.count(e)) continue;
      std::error_code ec;
      if (per_test_folders && depth == 1 && fs::is_directory(target / e, ec)) continue;
      if (per_test_folders && depth == 2 && names.count("<test>/" + p.filename().string())) continue;
      return false;
    }
    return true;
  };
  if (command == "sim")
    return all_in({"trajectory.csv", "events.csv", "summary.json"}, false) &&
           file_contains(target / "summary.json", "\"name\": \"icarus\"");
  if (command == "fit")
    return all_in({"fit.json", "<test>/trajectory.csv", "<test>/events.csv", "<test>/residuals.csv"}, true) &&
           file_contains(target / "fit.json", "\"icarus-fit-result/1\"");
  if (command == "synth")
    return all_in({"record.yaml", "telemetry.csv"}, false) && file_contains(target / "record.yaml", "\nsynth:");
  return false;
}

// Why target may not be replaced, or "" when it may (absent, empty, or an earlier icarus
// output holding only what its marker lists).
std::string why_not_replaceable(const fs::path& target, const std::string& command) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (ec || st.type() == fs::file_type::not_found) return {};
  if (st.type() == fs::file_type::symlink)
    return "is a symbolic link; icarus will not replace it (name the folder it points to, or a new folder)";
  if (st.type() != fs::file_type::directory)
    return "exists and is not a folder; icarus writes a folder of outputs and will not replace a file";
  std::vector<std::string> entries;
  for (auto it = fs::recursive_directory_iterator(target, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    entries.push_back(it->path().lexically_relative(target).generic_string());
  if (ec) return fmt::format("cannot be read ({}); icarus will not replace it", ec.message());
  if (entries.empty()) return {};
  const fs::path marker = target / output_marker;
  const bool has_marker = fs::is_regular_file(marker, ec);
  if (!has_marker && is_legacy_output(target, entries, command)) return {};
  if (!has_marker)
    return fmt::format("holds {} entr{} and no {} marker: it is not an icarus output folder, and icarus will "
                       "not replace it (choose a new folder, or move its contents away)",
                       entries.size(), entries.size() == 1 ? "y" : "ies", output_marker);
  std::set<std::string> allowed = {output_marker};
  try {
    std::ifstream in(marker, std::ios::binary);
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!j.is_object() || j.value("schema", "") != "icarus-output/1" || !j.contains("files") || !j["files"].is_array())
      throw std::runtime_error("not an icarus-output/1 marker");
    const std::string by = j.value("command", "");
    if (by != command) {
      return fmt::format("is the output of 'icarus {}', not of 'icarus {}'; icarus will not replace it", by, command);
    }
    for (const auto& e : j["files"]) {
      fs::path rel = e.get<std::string>();
      for (; !rel.empty(); rel = rel.parent_path()) allowed.insert(rel.generic_string());
    }
  } catch (const std::exception&) {
    return fmt::format("has a {} that is not a valid icarus marker; icarus will not replace it", output_marker);
  }
  std::vector<std::string> foreign;
  for (const auto& e : entries)
    if (!allowed.count(e)) foreign.push_back(e);
  if (!foreign.empty()) {
    std::sort(foreign.begin(), foreign.end());
    std::string list;
    for (std::size_t i = 0; i < foreign.size() && i < 3; ++i) list += (i ? ", " : "") + foreign[i];
    if (foreign.size() > 3) list += fmt::format(" and {} more", foreign.size() - 3);
    return fmt::format("is an earlier icarus output but also holds what icarus did not write ({}); icarus will not "
                       "replace it (move those away, or choose a new folder)",
                       list);
  }
  return {};
}

bool valid_relative(const std::string& rel) {
  if (rel.empty() || rel.front() == '/') return false;
  for (const auto& part : fs::path(rel)) {
    const std::string s = part.string();
    if (s.empty() || s == "." || s == ".." || s == output_marker) return false;
  }
  return true;
}

}  // namespace

struct OutputTarget::State {
  fs::path target, parent, tmp, lock;
  std::string name, command;
  int lock_fd = -1;
  bool published = false;
  std::vector<fs::path> created_ancestors;  // made by claim(); removed again if empty on failure
  std::vector<int> slots;                   // cleanup registry
  std::vector<int> tmp_slots;

  ~State() {
    std::error_code ec;
    if (!tmp.empty() && fs::exists(fs::symlink_status(tmp, ec))) fs::remove_all(tmp, ec);
    forget_cleanup(tmp_slots);
    if (lock_fd >= 0) {
      ::unlink(lock.c_str());  // unlinked while held: a waiter re-checks the inode
      ::close(lock_fd);
    }
    if (!published)
      for (auto it = created_ancestors.rbegin(); it != created_ancestors.rend(); ++it) ::rmdir(it->c_str());
    forget_cleanup(slots);
    if (g_active_targets.fetch_sub(1) == 1) g_cleanup_used.store(0);
  }
};

OutputTarget::OutputTarget(std::unique_ptr<State> s) : s_(std::move(s)) {}
OutputTarget::OutputTarget(OutputTarget&&) noexcept = default;
OutputTarget& OutputTarget::operator=(OutputTarget&&) noexcept = default;
OutputTarget::~OutputTarget() = default;
const std::string& OutputTarget::path() const { return s_->target.native(); }

OutputTarget OutputTarget::claim(const std::string& dir, std::string_view command) {
  if (dir.empty()) throw OutputError("the output folder is empty: name a folder with -o");
  g_active_targets.fetch_add(1);
  auto s = std::make_unique<State>();
  s->command = std::string(command);
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec).lexically_normal();
  if (ec) throw OutputError(fmt::format("{}: cannot resolve the output folder: {}", dir, ec.message()));
  if (p.filename().empty()) p = p.parent_path();  // "out/" -> "out"
  if (p.filename().empty() || p == p.root_path())
    throw OutputError(fmt::format("{}: is the filesystem root; name a folder for the outputs", dir));
  const fs::path parent = fs::weakly_canonical(p.parent_path(), ec);
  if (ec) throw OutputError(fmt::format("{}: cannot resolve its parent folder: {}", dir, ec.message()));
  s->parent = parent;
  s->name = p.filename().string();
  s->target = parent / s->name;
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  if (!ec) {
    const fs::path t = fs::weakly_canonical(s->target, ec);
    if (!ec) {
      auto mm = std::mismatch(t.begin(), t.end(), cwd.begin(), cwd.end());
      if (mm.first == t.end())
        throw OutputError(fmt::format("{}: is the current folder or one of its parents; icarus replaces its output "
                                      "folder whole, so name a folder of its own (for example out/run1)",
                                      dir));
    }
  }
  if (const std::string why = why_not_replaceable(s->target, s->command); !why.empty())
    throw OutputError(fmt::format("{}: {}", dir, why));

  // parents: made now (the lock lives there), removed again if the run fails
  for (fs::path a = s->parent; !a.empty() && !fs::exists(a, ec); a = a.parent_path()) s->created_ancestors.push_back(a);
  std::reverse(s->created_ancestors.begin(), s->created_ancestors.end());
  for (const auto& a : s->created_ancestors) {
    if (::mkdir(a.c_str(), 0777) != 0 && errno != EEXIST)
      throw OutputError(fmt::format("{}: cannot create folder {}: {}", dir, a.string(), errno_text(errno)));
    // a signal removes it too (rmdir: only while it is empty, so never once DIR is in it)
    s->slots.push_back(register_cleanup(a));
  }
  if (!fs::is_directory(s->parent, ec))
    throw OutputError(fmt::format("{}: its parent {} is not a folder", dir, s->parent.string()));

  install_handlers_once();
  s->lock = s->parent / fmt::format(".{}.icarus-lock", s->name);
  for (int attempt = 0;; ++attempt) {
    const int fd = ::open(s->lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw OutputError(fmt::format("{}: cannot create the lock file {}: {}", dir, s->lock.string(), errno_text(errno)));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      char buf[32] = {};
      const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
      ::close(fd);
      throw OutputError(fmt::format("{}: another icarus run{} is writing this folder; wait for it to finish or "
                                    "choose another folder",
                                    dir, n > 0 ? fmt::format(" (pid {})", std::string(buf, static_cast<std::size_t>(n))) : ""));
    }
    struct stat a {}, b {};
    if (::fstat(fd, &a) == 0 && ::stat(s->lock.c_str(), &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev) {
      s->lock_fd = fd;
      break;
    }
    ::close(fd);  // the holder unlinked it as we opened it: take the new one
    if (attempt > 100) throw OutputError(fmt::format("{}: cannot lock {}", dir, s->lock.string()));
  }
  s->slots.push_back(register_cleanup(s->lock));
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(s->lock_fd, 0) == 0) (void)!::pwrite(s->lock_fd, pid.data(), pid.size(), 0);

  // sweep temporary folders of earlier runs that were killed: we hold the lock, so no
  // live run owns them. A run killed between moving the old output aside and moving
  // the new one in (a filesystem without RENAME_EXCHANGE, publish()) left DIR absent and
  // the old output aside: that one is put back as DIR, not removed, and DIR is then
  // checked as any DIR is.
  const std::string stale_prefix = fmt::format(".{}.icarus-tmp-", s->name);
  const std::string aside_prefix = stale_prefix + "old-";
  bool restored = false;
  for (auto it = fs::directory_iterator(s->parent, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    if (entry.rfind(stale_prefix, 0) != 0) continue;
    std::error_code rec;
    if (!restored && entry.rfind(aside_prefix, 0) == 0 &&
        fs::symlink_status(s->target, rec).type() == fs::file_type::not_found &&
        ::rename(it->path().c_str(), s->target.c_str()) == 0) {
      restored = true;
      continue;
    }
    fs::remove_all(it->path(), rec);
  }
  if (restored)
    if (const std::string why = why_not_replaceable(s->target, s->command); !why.empty())
      throw OutputError(fmt::format("{}: {} (an interrupted earlier run had moved it aside; it is back in place)",
                                    dir, why));
  s->tmp = s->parent / (stale_prefix + pid);
  return OutputTarget(std::move(s));
}

void OutputTarget::publish(const FileList& files, const StreamedFiles& streamed) {
  State& s = *s_;
  if (s.published) throw OutputError(fmt::format("{}: already published", s.target.string()));
  std::vector<std::string> names;
  auto take_name = [&](const std::string& rel) {
    if (!valid_relative(rel)) throw OutputError(fmt::format("{}: bad output file name '{}'", s.target.string(), rel));
    names.push_back(fs::path(rel).generic_string());
  };
  for (const auto& f : files) take_name(f.first);
  for (const auto& f : streamed) take_name(f.first);
  std::sort(names.begin(), names.end());
  if (std::adjacent_find(names.begin(), names.end()) != names.end())
    throw OutputError(fmt::format("{}: two outputs share the name '{}'", s.target.string(),
                                  *std::adjacent_find(names.begin(), names.end())));
  std::error_code ec;
  fs::remove_all(s.tmp, ec);
  auto make_dir = [&](const fs::path& d) {
    s.tmp_slots.push_back(register_cleanup(d));
    if (::mkdir(d.c_str(), 0777) != 0 && errno != EEXIST)
      throw OutputError(fmt::format("{}: cannot create {}: {}", s.target.string(), d.string(), errno_text(errno)));
  };
  // (a file given whole, or made in pieces by its producer: each written as it comes)
  auto write_file = [&](const fs::path& p, const std::string* content, const std::function<void(const Sink&)>* make) {
    s.tmp_slots.push_back(register_cleanup(p));
    const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) throw OutputError(fmt::format("{}: cannot create: {}", p.string(), errno_text(errno)));
    try {
      if (content) write_all(fd, *content, p);
      else (*make)([&](std::string_view piece) { write_all(fd, piece, p); });
    } catch (...) {
      ::close(fd);
      throw;
    }
    if (::fsync(fd) != 0 || ::close(fd) != 0)
      throw OutputError(fmt::format("{}: cannot write to disk: {}", p.string(), errno_text(errno)));
  };
  make_dir(s.tmp);
  fault_point("tmp-created");
  std::set<fs::path> dirs = {s.tmp};
  // the streamed files first, then those given whole (fault points file-0, file-1, ... in
  // that order)
  for (std::size_t i = 0; i < streamed.size() + files.size(); ++i) {
    const bool whole = i >= streamed.size();
    const fs::path p = s.tmp / (whole ? files[i - streamed.size()].first : streamed[i].first);
    std::vector<fs::path> missing;
    for (fs::path d = p.parent_path(); !dirs.count(d); d = d.parent_path()) missing.push_back(d);
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
      make_dir(*it);
      dirs.insert(*it);
    }
    if (whole) write_file(p, &files[i - streamed.size()].second, nullptr);
    else write_file(p, nullptr, &streamed[i].second);
    fault_point(fmt::format("file-{}", i));
  }
  nlohmann::json marker = {{"schema", "icarus-output/1"}, {"command", s.command}, {"files", names}};
  const std::string marker_text = marker.dump(1) + "\n";
  write_file(s.tmp / output_marker, &marker_text, nullptr);
  for (const auto& d : dirs) fsync_path(d, true);
  fault_point("marker");

  // the target may have changed while the work ran (a user's file dropped into it)
  if (const std::string why = why_not_replaceable(s.target, s.command); !why.empty())
    throw OutputError(fmt::format("{}: {}", s.target.string(), why));
  fault_point("before-swap");
  // From the swap until the old output is removed, SIGINT, SIGTERM and SIGHUP wait: the
  // new output is in place and the old one sits at the temporary name, which the
  // cleanup handler cannot remove (it is not this run's and not empty), so a signal there
  // left it behind (issue 33). Delivered when the mask is restored, the signal then
  // finds the publish complete and nothing to clean.
  struct SignalsHeld {
    sigset_t held{}, before{};
    SignalsHeld() {
      sigemptyset(&held);
      for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&held, sig);
      ::pthread_sigmask(SIG_BLOCK, &held, &before);
    }
    ~SignalsHeld() { ::pthread_sigmask(SIG_SETMASK, &before, nullptr); }
    SignalsHeld(const SignalsHeld&) = delete;
    SignalsHeld& operator=(const SignalsHeld&) = delete;
  } held_during_swap;
  bool swapped = false;
  if (::renameat2(AT_FDCWD, s.tmp.c_str(), AT_FDCWD, s.target.c_str(), RENAME_NOREPLACE) == 0) {
    swapped = true;
  } else if (errno == EEXIST || errno == ENOTEMPTY) {
    if (const std::string why = why_not_replaceable(s.target, s.command); !why.empty())
      throw OutputError(fmt::format("{}: {}", s.target.string(), why));
    if (::renameat2(AT_FDCWD, s.tmp.c_str(), AT_FDCWD, s.target.c_str(), RENAME_EXCHANGE) != 0) {
      const int e = errno;
      if (e != EINVAL && e != ENOSYS)
        throw OutputError(fmt::format("{}: cannot swap the new output in: {}", s.target.string(), errno_text(e)));
      // a filesystem without RENAME_EXCHANGE: move the old aside, the new in, and back
      // on failure (the target is absent only between these two renames)
      // (named so the next run's claim() puts it back if this one dies between the two)
      const fs::path aside = s.parent / fmt::format(".{}.icarus-tmp-old-{}", s.name, ::getpid());
      if (::rename(s.target.c_str(), aside.c_str()) != 0)
        throw OutputError(fmt::format("{}: cannot move the old output aside: {}", s.target.string(), errno_text(errno)));
      if (::rename(s.tmp.c_str(), s.target.c_str()) != 0) {
        const int e2 = errno;
        ::rename(aside.c_str(), s.target.c_str());
        throw OutputError(fmt::format("{}: cannot move the new output in: {}", s.target.string(), errno_text(e2)));
      }
      fs::remove_all(aside, ec);
    }
    swapped = true;  // tmp now holds the old output
  } else if (errno == EINVAL || errno == ENOSYS) {
    if (::rename(s.tmp.c_str(), s.target.c_str()) != 0)
      throw OutputError(fmt::format("{}: cannot move the new output in: {}", s.target.string(), errno_text(errno)));
    swapped = true;
  } else {
    throw OutputError(fmt::format("{}: cannot move the new output in: {}", s.target.string(), errno_text(errno)));
  }
  // from here the new output is in place: the cleanup must not touch its files
  forget_cleanup(s.tmp_slots);
  s.published = swapped;
  fsync_path(s.parent, true);
  fault_point("after-swap");
  fs::remove_all(s.tmp, ec);  // the old output, if there was one
  fault_point("done");
}

void write_folder_atomic(const std::string& dir, const FileList& files, std::string_view command) {
  OutputTarget t = OutputTarget::claim(dir, command);
  t.publish(files);
}

FileList read_output_files(const std::string& dir) {
  const fs::path root(dir);
  std::vector<std::string> names;
  std::error_code ec;
  if (fs::is_regular_file(root / output_marker, ec)) {
    try {
      std::ifstream in(root / output_marker, std::ios::binary);
      const nlohmann::json j = nlohmann::json::parse(in);
      for (const auto& e : j.at("files")) names.push_back(e.get<std::string>());
    } catch (const std::exception& e) {
      throw OutputError(fmt::format("{}: cannot read {}: {}", dir, output_marker, e.what()));
    }
  } else {
    for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
      if (it->is_regular_file()) names.push_back(it->path().lexically_relative(root).generic_string());
    if (ec) throw OutputError(fmt::format("{}: cannot be read: {}", dir, ec.message()));
    std::sort(names.begin(), names.end());
  }
  FileList files;
  for (const auto& n : names) {
    if (!valid_relative(n)) throw OutputError(fmt::format("{}: its marker lists a bad file name '{}'", dir, n));
    std::ifstream in(root / n, std::ios::binary);
    if (!in) throw OutputError(fmt::format("{}: cannot read {}, which its marker lists", dir, (root / n).string()));
    std::ostringstream s;
    s << in.rdbuf();
    files.push_back({n, s.str()});
  }
  return files;
}

void write_file_atomic(const std::string& path, const std::string& content,
                       bool (*replaceable)(const std::string& existing), const std::string& why_kept) {
  const fs::path p = fs::absolute(path);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(p, ec);
  if (!ec && st.type() != fs::file_type::not_found) {
    if (st.type() != fs::file_type::regular)
      throw OutputError(fmt::format("{}: exists and is not a regular file; icarus will not replace it", path));
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    if (!replaceable || !replaceable(s.str())) throw OutputError(fmt::format("{}: {}", path, why_kept));
  }
  if (!fs::is_directory(p.parent_path(), ec))
    throw OutputError(fmt::format("{}: its folder {} does not exist", path, p.parent_path().string()));
  install_handlers_once();
  const fs::path tmp = p.parent_path() / fmt::format(".{}.icarus-tmp-{}", p.filename().string(), ::getpid());
  std::vector<int> slots = {register_cleanup(tmp)};
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    forget_cleanup(slots);
    throw OutputError(fmt::format("{}: cannot create: {}", tmp.string(), errno_text(errno)));
  }
  try {
    write_all(fd, content, tmp);
    if (::fsync(fd) != 0) throw OutputError(fmt::format("{}: cannot write to disk: {}", tmp.string(), errno_text(errno)));
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    forget_cleanup(slots);
    throw;
  }
  ::close(fd);
  if (::rename(tmp.c_str(), p.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    forget_cleanup(slots);
    throw OutputError(fmt::format("{}: cannot move the new file in: {}", path, errno_text(e)));
  }
  forget_cleanup(slots);
  fsync_path(p.parent_path(), true);
}

bool is_plain_name(std::string_view s, std::string* why) {
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  if (s.empty()) return fail("is empty");
  if (s.size() > 100) return fail("is longer than 100 characters");
  if (s.front() == '.' || s.front() == '-') return fail("may not start with '.' or '-'");
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-'))
      return fail("may hold only letters, digits, '.', '_' and '-' (it names a folder)");
  return true;
}

}  // namespace icarus::fit
