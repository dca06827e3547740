#include "core/base/output_files.h"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <set>
#include <system_error>

#include "core/base/errors.h"

namespace mavrisk {

namespace fs = std::filesystem;

namespace {

// Temporary files of live batches, for the signal handler: it may only read these pointers and
// call unlink and rename (async-signal-safe). A slot's target is set while its batch commits. A full
// registry only means no cleanup on a signal for that file.
constexpr int kSlots = 256;
std::atomic<char*> g_temporaries[kSlots];
std::atomic<char*> g_targets[kSlots];
std::atomic<char*> g_journals[kSlots];  // the commit journals of batches that commit

char* copyOf(const std::string& text) {
    char* copy = static_cast<char*>(std::malloc(text.size() + 1));
    if (copy) std::memcpy(copy, text.c_str(), text.size() + 1);
    return copy;
}

int registerIn(std::atomic<char*>* slots, const std::string& path) {
    char* copy = copyOf(path);
    if (!copy) return -1;
    for (int i = 0; i < kSlots; ++i) {
        char* expected = nullptr;
        if (slots[i].compare_exchange_strong(expected, copy)) return i;
    }
    std::free(copy);
    return -1;
}

int registerTemporary(const std::string& path) { return registerIn(g_temporaries, path); }

void unregisterTemporary(int slot) {
    if (slot < 0) return;
    std::free(g_targets[slot].exchange(nullptr));
    std::free(g_temporaries[slot].exchange(nullptr));
}

// All old or all new: a batch that has begun to rename its files over their targets is finished
// (the rest renamed), any other batch's temporary files are removed.
extern "C" void removeTemporariesAndDie(int sig) {
    for (int i = 0; i < kSlots; ++i) {
        const char* temporary = g_temporaries[i].load();
        if (!temporary) continue;
        if (const char* target = g_targets[i].load())
            (void)::rename(temporary, target);  // fails harmlessly for a file already renamed
        else
            ::unlink(temporary);
    }
    for (auto& journal : g_journals)
        if (const char* p = journal.load()) ::unlink(p);
    // SA_RESETHAND restored the default action: end the process the way the signal asks.
    ::raise(sig);
}

std::string errnoText(int error) { return std::strerror(error); }

bool processIsGone(const std::string& digits) {
    char* end = nullptr;
    const long pid = std::strtol(digits.c_str(), &end, 10);
    if (end == digits.c_str() || pid <= 0 || pid == ::getpid()) return false;
    return ::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH;
}

// Commit journals: ".mavrisk-commit-PID-N" in each folder of a batch of several files, written
// and fsync'ed before the first rename, removed after the last. Each holds "mavrisk-commit\n" and
// then, NUL-terminated, the temporary file and target of every file of the batch in that folder,
// as names within the folder.
constexpr const char* kJournalPrefix = ".mavrisk-commit-";
constexpr const char* kJournalHeader = "mavrisk-commit\n";

// Finishes the commits of processes that were killed (SIGKILL) between two renames: each file of
// such a journal whose temporary file is still there is renamed over its target, so the batch ends
// all new; then the journal is removed. Only journals of this user, naming temporary files of their
// own targets in this folder, are followed.
void finishInterruptedCommits(const fs::path& dir) {
    std::error_code ec;
    fs::directory_iterator it(dir, ec);
    if (ec) return;
    std::vector<fs::path> journals;
    for (; it != fs::directory_iterator(); it.increment(ec)) {
        if (ec) return;
        const std::string entry = it->path().filename().string();
        if (entry.rfind(kJournalPrefix, 0) != 0) continue;
        if (processIsGone(entry.substr(std::strlen(kJournalPrefix)))) journals.push_back(it->path());
    }
    for (const fs::path& journal : journals) {
        struct stat st {};
        const int fd = ::open(journal.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
        if (fd < 0) continue;
        std::string text;
        if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_uid == ::geteuid() && st.st_size < (1 << 20)) {
            char buf[4096];
            for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
        }
        ::close(fd);
        if (text.rfind(kJournalHeader, 0) == 0) {
            std::vector<std::string> names;
            for (std::size_t at = std::strlen(kJournalHeader), nul; (nul = text.find('\0', at)) != std::string::npos;
                 at = nul + 1)
                names.push_back(text.substr(at, nul - at));
            for (std::size_t k = 0; k + 1 < names.size(); k += 2) {
                const std::string &temporary = names[k], &target = names[k + 1];
                const bool plain = temporary.find('/') == std::string::npos && target.find('/') == std::string::npos &&
                                   !target.empty() && target != "." && target != "..";
                if (plain && temporary.rfind("." + target + ".tmp-", 0) == 0)
                    (void)::rename((dir / temporary).c_str(), (dir / target).c_str());
            }
        }
        ::unlink(journal.c_str());
    }
}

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
        if (processIsGone(entry.substr(prefix.size()))) {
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

namespace {

// "/dev/stdout", "/dev/stderr", "/dev/fd/N" and "/proc/self/fd/N" (a shell's redirection or process
// substitution): the descriptor this process already has open, when it is open.
std::optional<int> inheritedDescriptor(const fs::path& path) {
    const std::string name = path.string();
    int fd = -1;
    if (name == "/dev/stdout")
        fd = STDOUT_FILENO;
    else if (name == "/dev/stderr")
        fd = STDERR_FILENO;
    else
        for (const char* prefix : {"/dev/fd/", "/proc/self/fd/"})
            if (name.rfind(prefix, 0) == 0) {
                const std::string digits = name.substr(std::strlen(prefix));
                if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
                    return std::nullopt;
                fd = std::stoi(digits);
            }
    if (fd < 0 || ::fcntl(fd, F_GETFD) == -1) return std::nullopt;
    return fd;
}

// What a stream target is, following links: nullopt for a path that is not a stream.
enum class StreamKind { Descriptor, Device, Fifo, Socket };
std::optional<StreamKind> streamKindOf(const fs::path& path) {
    if (inheritedDescriptor(path)) return StreamKind::Descriptor;
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return std::nullopt;
    if (S_ISCHR(st.st_mode)) return StreamKind::Device;
    if (S_ISFIFO(st.st_mode)) return StreamKind::Fifo;
    if (S_ISSOCK(st.st_mode)) return StreamKind::Socket;
    return std::nullopt;
}

// Writes `contents` through a stream target: the inherited descriptor, or the device, FIFO (which
// waits for its reader, as Unix writers do) or Unix-domain stream socket the path names.
void writeToStream(const fs::path& path, const std::string& contents) {
    if (const std::optional<int> fd = inheritedDescriptor(path)) {
        writeAll(*fd, contents, path);
        return;
    }
    int fd = -1;
    if (streamKindOf(path) == StreamKind::Socket) {
        sockaddr_un address{};
        address.sun_family = AF_UNIX;
        if (path.string().size() >= sizeof address.sun_path)
            throw FileError(path.string() + ": the socket's path is too long to connect to");
        std::strcpy(address.sun_path, path.c_str());
        fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
        if (fd >= 0 && ::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
            const int error = errno;
            ::close(fd);
            throw FileError(path.string() + ": cannot connect to the socket (" + errnoText(error) + ")");
        }
    } else {
        fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    }
    if (fd < 0) throw FileError(path.string() + ": cannot be written (" + errnoText(errno) + ")");
    try {
        writeAll(fd, contents, path);
    } catch (const FileError&) {
        ::close(fd);
        throw;
    }
    if (::close(fd) != 0) throw FileError(path.string() + ": writing failed (" + errnoText(errno) + ")");
}

}  // namespace

bool isStreamTarget(const fs::path& path) { return streamKindOf(path).has_value(); }

void checkOutputPath(const fs::path& path) {
    const std::string name = path.string();
    if (path.empty()) throw FileError("an output file name is empty");
    if (!path.has_filename()) throw FileError(name + ": names a folder, not a file");
    if (isStreamTarget(path)) return;
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(path, ec);
    if (!ec && fs::exists(st)) {
        if (fs::is_symlink(st))
            throw FileError(name + ": is a symbolic link; refusing to replace it (give the file it points to)");
        if (fs::is_directory(st)) throw FileError(name + ": is a folder, not a file");
        if (fs::is_block_file(st)) throw FileError(name + ": is a block device; refusing to write to it");
        if (!fs::is_regular_file(st)) throw FileError(name + ": is neither a regular file nor a stream; refusing it");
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
    if (isStreamTarget(path)) {  // held until commit, then written through
        streams_.push_back({path, contents});
        return;
    }
    for (const Staged& s : staged_)
        if (sameFile(s.target, path)) throw FileError(path.string() + ": is given as two outputs");
    const fs::path dir = folderOf(path);
    const std::string name = path.filename().string();
    finishInterruptedCommits(dir);  // before the stale temporary files: a journal may still need them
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
    for (const Staged& s : staged_) folders.insert(folderOf(s.target));
    // Several files: a journal in each folder first (the batch is finished by the next run that
    // writes there should this one be killed between two renames), and the signal handler renames
    // the rest instead of removing them from here on.
    std::vector<std::pair<std::string, int>> journals;  // path, registry slot
    const auto removeJournals = [&] {
        for (const auto& [journal, slot] : journals) {
            ::unlink(journal.c_str());
            if (slot >= 0) std::free(g_journals[slot].exchange(nullptr));
        }
        journals.clear();
    };
    if (staged_.size() > 1) {
        static std::atomic<unsigned> counter{0};
        for (const fs::path& dir : folders) {
            std::string text = kJournalHeader;
            for (const Staged& s : staged_)
                if (folderOf(s.target) == dir)
                    text += s.temporary.filename().string() + '\0' + s.target.filename().string() + '\0';
            const fs::path journal =
                dir / (std::string(kJournalPrefix) + std::to_string(::getpid()) + "-" + std::to_string(counter++));
            const int slot = registerIn(g_journals, journal.string());
            journals.emplace_back(journal.string(), slot);
            const int fd = ::open(journal.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
            bool written = fd >= 0;
            if (written) {
                try {
                    writeAll(fd, text, journal);
                } catch (const FileError&) {
                    written = false;
                }
                written = ::fsync(fd) == 0 && written;
                written = ::close(fd) == 0 && written;
            }
            if (!written) {
                const int error = errno;
                removeJournals();
                discard();
                throw FileError(journal.string() + ": the commit journal cannot be written (" + errnoText(error) +
                                "); no output was replaced");
            }
        }
        for (const fs::path& dir : folders) fsyncFolder(dir);
        for (const Staged& s : staged_)
            if (s.registration >= 0) g_targets[s.registration].store(copyOf(s.target.string()));
    }
    for (std::size_t i = 0; i < staged_.size(); ++i) {
        Staged& s = staged_[i];
        if (::rename(s.temporary.c_str(), s.target.c_str()) != 0) {
            const int error = errno;
            std::string replaced;
            for (std::size_t k = 0; k < i; ++k) replaced += (replaced.empty() ? "" : ", ") + staged_[k].target.string();
            const std::string target = s.target.string();
            staged_.erase(staged_.begin(), staged_.begin() + static_cast<std::ptrdiff_t>(i));
            discard();
            removeJournals();
            throw FileError(target + ": cannot be replaced (" + errnoText(error) + ")" +
                            (replaced.empty() ? std::string() : "; already replaced: " + replaced));
        }
        unregisterTemporary(s.registration);
        s.registration = -1;
        // Test hook (tests/core/test_cli.cpp): stop between the first and the second rename, so a
        // test can signal or kill the process where a batch is half committed.
        if (i == 0 && staged_.size() > 1 && std::getenv("MAVRISK_TEST_HOLD_BETWEEN_RENAMES")) {
            static const char kNote[] = "mavrisk: one output renamed\n";
            (void)::write(STDERR_FILENO, kNote, sizeof kNote - 1);
            for (;;) ::pause();
        }
    }
    staged_.clear();
    for (const fs::path& dir : folders) fsyncFolder(dir);
    removeJournals();
    std::vector<HeldStream> streams = std::move(streams_);
    streams_.clear();
    for (const HeldStream& s : streams) writeToStream(s.target, s.contents);
}

void AtomicFileBatch::discard() noexcept {
    for (Staged& s : staged_) {
        ::unlink(s.temporary.c_str());
        unregisterTemporary(s.registration);
    }
    staged_.clear();
    streams_.clear();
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
