#include "renderer/plugin_loader.h"

#include <dlfcn.h>
#include <elf.h>
#include <link.h>
#include <fcntl.h>
#include <dirent.h>
#include <pthread.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <exception>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include "renderer/error.h"
#include "renderer/registry.h"

namespace sweep {
namespace fs = std::filesystem;

namespace {

bool is_path(const std::string& s) {
  return s.find('/') != std::string::npos || (s.size() > 3 && s.compare(s.size() - 3, 3, ".so") == 0);
}

std::string find_by_name(const std::string& name, const std::string& context) {
  const char* env = std::getenv("SWEEP_PLUGIN_PATH");
  std::string folders = env ? env : "";
  std::istringstream in(folders);
  std::string dir;
  while (std::getline(in, dir, ':')) {
    if (dir.empty()) continue;
    for (const std::string& f : {"lib" + name + ".so", name + ".so"}) {
      std::error_code ec;
      fs::path p = fs::absolute(fs::path(dir) / f, ec);  // relative folders: from the current one
      if (!ec && fs::is_regular_file(p, ec)) return p.string();
    }
  }
  throw InputError(context + ": no plugin \"" + name + "\" (lib" + name + ".so) in SWEEP_PLUGIN_PATH" +
                   (folders.empty() ? " (unset)" : "=" + folders));
}

// What is wrong with an ELF library's layout, or "". dlopen maps each segment from the file and
// the loader then reads it: a segment that runs past the end of a truncated file is a SIGBUS in
// the middle of dlopen (a library cut at 5000 bytes killed the process), not an error it returns.
// So the headers are read here and every segment must lie within the file; anything that is not a
// 64-bit little-endian ELF is left to dlopen, which refuses it cleanly. (Only the plugin's own
// file: a truncated library it depends on is loaded by dlopen unchecked.)
std::string elf_layout_problem(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return "";
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st{};
  if (::fstat(fd, &st) != 0) return "";
  const uint64_t size = uint64_t(st.st_size);
  Elf64_Ehdr eh{};
  if (::pread(fd, &eh, sizeof eh, 0) != ssize_t(sizeof eh)) return "";
  if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0 || eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB)
    return "";  // not this machine's kind of ELF: dlopen says so
  const std::string cut = "truncated or damaged ELF file (";
  if (eh.e_phentsize != sizeof(Elf64_Phdr) || eh.e_phnum == 0) return cut + "no program headers)";
  if (eh.e_phoff > size || uint64_t(eh.e_phnum) * sizeof(Elf64_Phdr) > size - eh.e_phoff) return cut + "program headers past its end)";
  for (unsigned i = 0; i < eh.e_phnum; ++i) {
    Elf64_Phdr ph{};
    if (::pread(fd, &ph, sizeof ph, off_t(eh.e_phoff + uint64_t(i) * sizeof ph)) != ssize_t(sizeof ph)) return cut + "unreadable)";
    if (ph.p_type == PT_NULL) continue;
    if (ph.p_offset > size || ph.p_filesz > size - ph.p_offset)
      return cut + "segment " + std::to_string(i) + " needs " + std::to_string(ph.p_offset + ph.p_filesz) + " bytes, the file has " +
             std::to_string(size) + ")";
  }
  return "";
}

// The libraries an ELF file names as DT_NEEDED (its direct dependencies), read from the file
// without loading it; empty if it is not a 64-bit little-endian ELF or the entries cannot be read.
// Every offset and size comes from the file and is checked against its size before use.
std::vector<std::string> needed_libraries(const std::string& path) {
  std::vector<std::string> out;
  // O_NONBLOCK: a path swapped for a FIFO since the caller's check must not block the open.
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return out;
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st{};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return out;
  const uint64_t size = uint64_t(st.st_size);
  Elf64_Ehdr eh{};
  if (::pread(fd, &eh, sizeof eh, 0) != ssize_t(sizeof eh) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0 ||
      eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB || eh.e_phentsize != sizeof(Elf64_Phdr) ||
      eh.e_phoff > size || uint64_t(eh.e_phnum) * sizeof(Elf64_Phdr) > size - eh.e_phoff)
    return out;
  std::vector<Elf64_Phdr> ph(eh.e_phnum);
  if (!ph.empty() && ::pread(fd, ph.data(), ph.size() * sizeof(Elf64_Phdr), off_t(eh.e_phoff)) != ssize_t(ph.size() * sizeof(Elf64_Phdr)))
    return out;
  const Elf64_Phdr* dyn = nullptr;
  for (const auto& h : ph)
    if (h.p_type == PT_DYNAMIC) dyn = &h;
  if (!dyn || dyn->p_offset > size || dyn->p_filesz > size - dyn->p_offset) return out;
  std::vector<Elf64_Dyn> entries(std::min<uint64_t>(dyn->p_filesz / sizeof(Elf64_Dyn), 1 << 16));
  if (entries.empty() || ::pread(fd, entries.data(), entries.size() * sizeof(Elf64_Dyn), off_t(dyn->p_offset)) !=
                             ssize_t(entries.size() * sizeof(Elf64_Dyn)))
    return out;
  uint64_t strtab = 0, strsz = 0;
  std::vector<uint64_t> names;
  for (const auto& e : entries) {
    if (e.d_tag == DT_NULL) break;
    if (e.d_tag == DT_STRTAB) strtab = e.d_un.d_ptr;
    if (e.d_tag == DT_STRSZ) strsz = e.d_un.d_val;
    if (e.d_tag == DT_NEEDED) names.push_back(e.d_un.d_val);
  }
  // DT_STRTAB is an address: the file offset is that of the loadable segment that holds it.
  uint64_t str_off = 0;
  bool mapped = false;
  for (const auto& h : ph)
    if (h.p_type == PT_LOAD && strtab >= h.p_vaddr && strtab - h.p_vaddr < h.p_filesz && h.p_offset <= size &&
        strtab - h.p_vaddr <= size - h.p_offset) {
      str_off = h.p_offset + (strtab - h.p_vaddr), mapped = true;
      break;
    }
  if (!mapped || str_off > size || strsz > size - str_off) return out;
  // Each name read on its own, at most 4 KiB (a library name is far shorter), wherever it sits in
  // the table: no buffer the size of a table the file claims.
  for (uint64_t n : names) {
    if (n >= strsz) continue;
    char buf[4096];
    const size_t want = size_t(std::min<uint64_t>(sizeof buf, strsz - n));
    const ssize_t got = ::pread(fd, buf, want, off_t(str_off + n));
    if (got <= 0) continue;
    out.emplace_back(buf, strnlen(buf, size_t(got)));
  }
  return out;
}

// The other Sweep cores in the process: loaded objects named libsweep.so* that are not this core
// (the object that holds registration_count()), compared by file.
std::vector<std::string> foreign_cores() {
  std::vector<std::string> found;
  Dl_info self{};
  if (!dladdr(reinterpret_cast<void*>(&registration_count), &self) || !self.dli_fname) return found;
  std::error_code ec;
  struct Search {
    fs::path own;
    std::vector<std::string>& found;
  } search{fs::canonical(self.dli_fname, ec), found};
  if (ec) return found;
  dl_iterate_phdr([](dl_phdr_info* info, size_t, void* data) -> int {
    auto& s = *static_cast<Search*>(data);
    if (!info->dlpi_name || fs::path(info->dlpi_name).filename().string().rfind("libsweep.so", 0) != 0) return 0;
    std::error_code e;
    const fs::path canon = fs::canonical(info->dlpi_name, e);
    if (e || canon != s.own) s.found.push_back(info->dlpi_name);
    return 0;
  }, &search);
  return found;
}

// True in a trial child (below): a plugin its static initialisers load is opened directly there,
// without the lock (held by the parent's thread, which the child does not have) or another trial.
bool g_in_trial_child = false;

bool single_threaded() {
  DIR* d = ::opendir("/proc/self/task");
  if (!d) return false;
  int n = 0;
  while (const dirent* e = ::readdir(d))
    if (e->d_name[0] != '.') ++n;
  ::closedir(d);
  return n == 1;
}

// What loading the library did to a child process that tried it first, or "". dlopen runs the
// library's static initialisers and maps the libraries it needs: an initialiser that throws ends
// the process (std::terminate), one that crashes or a truncated library it needs kills it (SIGSEGV,
// SIGBUS), one that never returns hangs it; none is an error dlopen could return. In a child (its
// output discarded, every signal at its default, killed if this process dies, _exit after) that
// costs the child only, and the initialisers run twice. Best effort: only while this process has
// one thread (a fork copies no other thread, and a lock one of them held, the dynamic loader's
// among them, would stay locked in the child), and not where fork fails; then "", and the plugin
// is loaded directly, as before.
std::string load_in_child_problem(const std::string& path) {
  if (g_in_trial_child || !single_threaded()) return "";
  sigset_t all, old;
  sigfillset(&all);
  ::pthread_sigmask(SIG_SETMASK, &all, &old);  // no handler of ours may run in the child
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    g_in_trial_child = true;
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(0);
    for (int s = 1; s < NSIG; ++s) std::signal(s, SIG_DFL);  // SIGBUS kills, whoever installed a handler
    sigset_t none;
    sigemptyset(&none);
    ::pthread_sigmask(SIG_SETMASK, &none, nullptr);
    if (int null = ::open("/dev/null", O_WRONLY); null >= 0) {
      ::dup2(null, STDOUT_FILENO);
      ::dup2(null, STDERR_FILENO);
    }
    // An initialiser's exception leaves dlopen by unwinding (or ends in std::terminate where the
    // compiler took glibc's noexcept at its word): either way the child stops here, with 4. The
    // call goes through a volatile pointer of a type that may throw: called directly (or through a
    // pointer the compiler can see through), the catch would be dropped as unreachable.
    std::set_terminate([] { ::_exit(4); });
    void* (*volatile open_library)(const char*, int) = &dlopen;
    int code = 3;
    try {
      // Closed again here: its finalisers (DT_FINI, destructors) run too, which in this process
      // would run at exit, after the command's output is written (a damaged dynamic section can
      // point them anywhere). Best effort: glibc keeps a library that defines a new
      // STB_GNU_UNIQUE symbol (a template's static, with GCC) loaded, and then they do not run.
      if (void* handle = open_library(path.c_str(), RTLD_NOW | RTLD_LOCAL)) {
        code = 0;
        ::dlclose(handle);
      }
    } catch (...) {
      code = 4;
    }
    ::_exit(code);
  }
  ::pthread_sigmask(SIG_SETMASK, &old, nullptr);
  if (pid < 0) return "";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) return "";  // reaped by someone else (SIGCHLD ignored): no verdict
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      return "still loading after 30 s in a trial process (a static initialiser that never returns?)";
    }
    ::usleep(1000);
  }
  if (WIFSIGNALED(status))
    return std::string("loading it killed a trial process (") + strsignal(WTERMSIG(status)) +
           "): a static initialiser or finaliser that crashes, or a library it needs that is truncated or damaged";
  const int code = WEXITSTATUS(status);
  if (code == 4) return "a static initialiser of it (or of a library it needs) throws an exception, tried in a trial process";
  if (code != 0 && code != 3)  // 3: dlopen refused it, which the real dlopen reports
    return "a static initialiser ended a trial process with exit status " + std::to_string(code);
  return "";
}

}  // namespace

void load_plugin(const std::string& name_or_path, const std::string& base_dir, const std::string& context) {
  // Recursive: a plugin's static initialiser may load another plugin.
  static std::recursive_mutex mutex;
  static std::map<std::string, std::string> loaded;  // canonical path -> "" or the error it gave
  std::unique_lock<std::recursive_mutex> lock(mutex, std::defer_lock);
  if (!g_in_trial_child) lock.lock();
  fs::path p;
  if (is_path(name_or_path)) {
    p = name_or_path;
    if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
  } else {
    p = find_by_name(name_or_path, context);
  }
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    throw InputError(context + ": plugin " + p.string() + (fs::exists(p, ec) ? ": not a regular file" : ": no such file"));
  fs::path canon = fs::canonical(p, ec);
  if (ec) canon = p;
  if (auto it = loaded.find(canon.string()); it != loaded.end()) {
    // Loaded before: fine, or the same error again (a half-registered plugin is never "loaded").
    if (!it->second.empty()) throw InputError(context + ": " + it->second);
    return;
  }
  registration_conflicts().clear();
  const size_t before = registration_count();
  // RTLD_NOW: an unresolved symbol is an error here, not a crash in the middle of a render.
  // RTLD_LOCAL: two plugins cannot replace each other's symbols. The handle is never closed: the
  // registrations point into the library.
  if (std::string problem = elf_layout_problem(canon.string()); !problem.empty())
    throw InputError(context + ": cannot load plugin " + p.string() + ": " + problem);
  // A plugin built for another version needs another libsweep.so (0.1's libsweep.so.0, this one's
  // SWEEP_SONAME). Loaded, it would bind to this core's registries through the global symbol scope
  // and pass spectra and hits through the old layout: refused by name before any of its code runs
  // (by name, so a symlink from the old name to this core is refused too).
  for (const std::string& lib : needed_libraries(canon.string()))
    if (const std::string base = fs::path(lib).filename().string(); base.rfind("libsweep.so", 0) == 0 && base != SWEEP_SONAME)
      throw InputError(context + ": cannot load plugin " + p.string() + ": it was built for another Sweep (it needs " + lib +
                       "; this is Sweep " SWEEP_VERSION ", " SWEEP_SONAME "): rebuild it against this one");
  const std::vector<std::string> cores_before = foreign_cores();
  if (std::string problem = load_in_child_problem(canon.string()); !problem.empty()) {
    loaded[canon.string()] = "cannot load plugin " + p.string() + ": " + problem;  // not tried again
    throw InputError(context + ": " + loaded[canon.string()]);
  }
  if (!dlopen(canon.c_str(), RTLD_NOW | RTLD_LOCAL)) {
    const char* e = dlerror();
    std::string msg = e ? e : "unknown error";
    for (auto& c : msg)
      if (c == '\n' || c == '\r') c = ' ';
    throw InputError(context + ": cannot load plugin " + p.string() + ": " + msg);
  }
  // Another core that came in with a library the plugin needs (not named by the plugin itself);
  // or one an earlier, refused plugin brought (never unloaded): this plugin may reach it too.
  std::string other, earlier;
  for (const std::string& c : foreign_cores())
    (std::find(cores_before.begin(), cores_before.end(), c) == cores_before.end() ? other : earlier) = c;
  std::string error;
  if (!other.empty())
    error = "plugin " + p.string() + " was built against another Sweep core (" + other + " is loaded with it; this is Sweep " +
            SWEEP_VERSION + "): rebuild it against this one";
  else if (!earlier.empty())
    error = "plugin " + p.string() + " not used: another Sweep core (" + earlier +
            ") was loaded by an earlier plugin in this process; start a new process without that plugin";
  else if (!registration_conflicts().empty())
    error = "plugin " + p.string() + " registers " + registration_conflicts().front() + ", a name that already exists";
  else if (registration_count() == before)
    error = "plugin " + p.string() + " registers nothing (is it linked against Sweep::core, with default symbol visibility?)";
  loaded[canon.string()] = error;
  if (!error.empty()) throw InputError(context + ": " + error);
}

}  // namespace sweep
