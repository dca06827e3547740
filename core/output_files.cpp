#include "core/output_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <set>
#include <system_error>

#include "core/errors.h"

namespace mavrisk {

namespace fs = std::filesystem;

namespace {

// Temporary files of live batches, for the signal handler: it may only read these pointers and
// call unlink (async-signal-safe). A full registry only means no cleanup on a signal for that file.
constexpr int kSlots = 256;
std::atomic<char*> g_temporaries[kSlots];

int registerTemporary(const std::string& path) {
    char* copy = static_cast<char*>(std::malloc(path.size() + 1));
    if (!copy) return -1;
    std::memcpy(copy, path.c_str(), path.size() + 1);
    for (int i = 0; i < kSlots; ++i) {
        char* expected = nullptr;
        if (g_temporaries[i].compare_exchange_strong(expected, copy)) return i;
    }
    std::free(copy);
    return -1;
}

void unregisterTemporary(int slot) {
    if (slot < 0) return;
    std::free(g_temporaries[slot].exchange(nullptr));
}

extern "C" void removeTemporariesAndDie(int sig) {
    for (auto& slot : g_temporaries)
        if (const char* p = slot.load()) ::unlink(p);
    // SA_RESETHAND restored the default action: end the process the way the signal asks.
    ::raise(sig);
}

std::string errnoText(int error) { return std::strerror(error); }

// ".NAME.tmp-PID-N" files of processes that no longer exist (a run killed with SIGKILL).
void removeStaleTemporaries(const fs::path& dir, const std::string& name) {
    const std::string prefix = "." + name + ".tmp-";
    std::error_code ec;
    fs::directory_iterator it(dir, ec);
    if (ec) return;
    for (; it != fs::directory_iterator(); it.increment(ec)) {
        if (ec) return;
        const std::string entry = it->path().filename().string();
        if (entry.rfind(prefix, 0) != 0) continue;
        const std::string rest = entry.substr(prefix.size());
        char* end = nullptr;
        const long pid = std::strtol(rest.c_str(), &end, 10);
        if (end == rest.c_str() || pid <= 0 || pid == ::getpid()) continue;
        if (::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) {
            std::error_code ignored;
            fs::remove(it->path(), ignored);
        }
    }
}

void writeAll(int fd, const std::string& contents, const fs::path& target) {
    const char* p = contents.data();
    std::size_t left = contents.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw FileError(target.string() + ": writing failed (" + errnoText(errno) + ")");
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
}

void fsyncFolder(const fs::path& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;  // the rename happened; durability of the folder entry is best effort here
    (void)::fsync(fd);
    ::close(fd);
}

fs::path folderOf(const fs::path& path) { return path.has_parent_path() ? path.parent_path() : fs::path("."); }

}  // namespace

void checkOutputPath(const fs::path& path) {
    const std::string name = path.string();
    if (path.empty()) throw FileError("an output file name is empty");
    if (!path.has_filename()) throw FileError(name + ": names a folder, not a file");
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(path, ec);
    if (!ec && fs::exists(st)) {
        if (fs::is_symlink(st))
            throw FileError(name + ": is a symbolic link; refusing to replace it (give the file it points to)");
        if (fs::is_directory(st)) throw FileError(name + ": is a folder, not a file");
        if (!fs::is_regular_file(st))
            throw FileError(name + ": is not a regular file (a device, pipe or socket); refusing to write to it");
        return;
    }
    const fs::path dir = folderOf(path);
    if (!fs::is_directory(dir, ec)) throw FileError(name + ": the folder " + dir.string() + " does not exist");
}

bool sameFile(const fs::path& a, const fs::path& b) {
    std::error_code ec;
    if (fs::exists(a, ec) && fs::exists(b, ec)) {
        const bool same = fs::equivalent(a, b, ec);
        if (!ec) return same;
    }
    const fs::path ca = fs::weakly_canonical(fs::absolute(a, ec), ec);
    const fs::path cb = fs::weakly_canonical(fs::absolute(b, ec), ec);
    return ca == cb;
}

AtomicFileBatch::~AtomicFileBatch() { discard(); }

void AtomicFileBatch::stage(const fs::path& path, const std::string& contents) {
    checkOutputPath(path);
    for (const Staged& s : staged_)
        if (sameFile(s.target, path)) throw FileError(path.string() + ": is given as two outputs");
    const fs::path dir = folderOf(path);
    const std::string name = path.filename().string();
    removeStaleTemporaries(dir, name);
    static std::atomic<unsigned> counter{0};
    Staged s;
    s.target = path;
    s.temporary = dir / ("." + name + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    // Registered before it exists, so a signal at any point after open removes it.
    s.registration = registerTemporary(s.temporary.string());
    const int fd = ::open(s.temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        const int error = errno;
        unregisterTemporary(s.registration);
        throw FileError(path.string() + ": cannot be written (" + errnoText(error) + ")");
    }
    int error = 0;
    try {
        struct stat old {};
        if (::stat(path.c_str(), &old) == 0) (void)::fchmod(fd, old.st_mode & 07777);  // keep the file's mode
        writeAll(fd, contents, path);
        if (::fsync(fd) != 0) error = errno;
    } catch (const FileError&) {
        ::close(fd);
        ::unlink(s.temporary.c_str());
        unregisterTemporary(s.registration);
        throw;
    }
    if (::close(fd) != 0 && error == 0) error = errno;
    if (error != 0) {
        ::unlink(s.temporary.c_str());
        unregisterTemporary(s.registration);
        throw FileError(path.string() + ": writing failed (" + errnoText(error) + ")");
    }
    staged_.push_back(std::move(s));
}

void AtomicFileBatch::commit() {
    std::set<fs::path> folders;
    for (std::size_t i = 0; i < staged_.size(); ++i) {
        Staged& s = staged_[i];
        if (::rename(s.temporary.c_str(), s.target.c_str()) != 0) {
            const int error = errno;
            const std::string target = s.target.string();
            staged_.erase(staged_.begin(), staged_.begin() + static_cast<std::ptrdiff_t>(i));
            discard();
            throw FileError(target + ": cannot be replaced (" + errnoText(error) + ")");
        }
        unregisterTemporary(s.registration);
        s.registration = -1;
        folders.insert(folderOf(s.target));
    }
    staged_.clear();
    for (const fs::path& dir : folders) fsyncFolder(dir);
}

void AtomicFileBatch::discard() noexcept {
    for (Staged& s : staged_) {
        ::unlink(s.temporary.c_str());
        unregisterTemporary(s.registration);
    }
    staged_.clear();
}

void writeFileAtomically(const fs::path& path, const std::string& contents) {
    AtomicFileBatch batch;
    batch.stage(path, contents);
    batch.commit();
}

void installTempFileCleanup() {
    static std::atomic<bool> installed{false};
    if (installed.exchange(true)) return;
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;  // e.g. nohup's SIG_IGN
        struct sigaction sa {};
        sa.sa_handler = removeTemporariesAndDie;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESETHAND | SA_NODEFER;
        ::sigaction(sig, &sa, nullptr);
    }
}

}  // namespace mavrisk
