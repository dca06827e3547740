#pragma once
// Output files written so that no run corrupts anything: each file is staged in a temporary file
// beside its target (flushed and fsync'ed), and all files of one batch are renamed over their
// targets together at commit (then the folders are fsync'ed). A batch destroyed before its commit,
// or a run ended by SIGINT / SIGTERM / SIGHUP (after installTempFileCleanup) before it, leaves no
// temporary file behind and the old targets untouched. Temporary files of processes that died
// (kill -9) are removed the next time the same target is written.
//
// All old or all new: a batch of several files first writes a commit journal into each of its
// folders (".mavrisk-commit-PID-N": the temporary file and target of each of its files there,
// fsync'ed with the folder), then renames, then removes the journals. A signal during the renames
// has the handler rename the rest (all new). A run killed with SIGKILL between two renames leaves
// its journal: the next batch staged in that folder by any run finishes those renames first (all
// new), before stale temporary files are removed. Journals of other users, or naming files outside
// their folder or not the temporary files of their targets, are not followed.
//
// Streams are written through, not replaced: a character device (/dev/null, a terminal), a FIFO,
// a Unix-domain socket, or a descriptor the process already has ("/dev/stdout", "/dev/stderr",
// "/dev/fd/N", "/proc/self/fd/N": a shell's redirection or process substitution), links followed.
// Their text is held until commit and then written, so a batch that fails before it writes nothing
// anywhere. Other symbolic links, folders and block devices are refused (a link to a regular file
// is not followed: give the file it points to), so a run never replaces a link.
#include <filesystem>
#include <string>
#include <vector>

namespace mavrisk {

// Throws FileError naming the path when it cannot be an output file: an existing target that is
// neither a regular file nor a stream (a symbolic link to a regular file, a folder, a block device),
// or a folder that does not exist.
void checkOutputPath(const std::filesystem::path& path);

// True for a target written through rather than replaced (see above).
bool isStreamTarget(const std::filesystem::path& path);

// True when both name the same file: the same inode when both exist, else the same absolute path
// after resolving the links of the existing part.
bool sameFile(const std::filesystem::path& a, const std::filesystem::path& b);

class AtomicFileBatch {
public:
    AtomicFileBatch() = default;
    AtomicFileBatch(const AtomicFileBatch&) = delete;
    AtomicFileBatch& operator=(const AtomicFileBatch&) = delete;
    ~AtomicFileBatch();  // removes what was staged and not committed

    // Writes `contents` to a temporary file beside `path` (a stream target's are held instead);
    // FileError (and nothing staged kept for this path) when the target is refused
    // (checkOutputPath) or the write fails.
    void stage(const std::filesystem::path& path, const std::string& contents);
    // Renames every staged file over its target (journalled as above when there are several), then
    // fsyncs their folders, then writes the held streams. A rename that fails throws FileError naming
    // the files already replaced; the files not yet renamed are removed.
    void commit();
    // Removes the staged files (also done by the destructor).
    void discard() noexcept;
    std::size_t size() const { return staged_.size() + streams_.size(); }

private:
    struct Staged {
        std::filesystem::path target, temporary;
        int registration = -1;  // slot in the signal-cleanup registry
    };
    std::vector<Staged> staged_;
    struct HeldStream {
        std::filesystem::path target;
        std::string contents;
    };
    std::vector<HeldStream> streams_;
};

// One file, atomically (a batch of one).
void writeFileAtomically(const std::filesystem::path& path, const std::string& contents);

// Installs SIGINT, SIGTERM and SIGHUP handlers that remove the temporary files of every live batch,
// then end the process with the signal's default action. Idempotent; for command-line runs.
void installTempFileCleanup();

}  // namespace mavrisk
