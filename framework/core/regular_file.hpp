// Opening the files of a run directory only when they are regular files. A symbolic link
// there would make a write change the file it points to (another run's progress.csv, a file
// outside the directory), and a FIFO or device would block open() or read() forever, with
// the directory's lock held. Every check is made without opening anything that is not a
// regular file, and again on the open descriptor (fstat), so nothing can block.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>

namespace pois {

// Whether a symbolic link at the path's last component is refused (the files pois writes)
// or followed (files only read, e.g. by plot and eval).
enum class Links { refuse, follow };

// The type of file `mode` (st_mode) says: "a regular file", "a directory", "a FIFO (named
// pipe)", "a character device", ...
std::string file_type_name(mode_t mode);
// What a file of type `mode` is when it is not a regular file ("is a FIFO (named pipe), not
// a regular file"); empty for a regular file.
std::string file_type_problem(mode_t mode);

// Why `path` cannot be one of a run directory's files, without opening it: "is a symbolic
// link (to ...)" with Links::refuse, or what file_type_problem says; empty when it is a
// regular file or does not exist.
std::string special_file_problem(const std::filesystem::path& path, Links links);

// open(2) of a regular file with `flags` (access and creation flags; O_CLOEXEC, O_NONBLOCK
// and, with Links::refuse, O_NOFOLLOW are added). Throws InputError naming the path when it
// is a symbolic link (Links::refuse) or not a regular file; returns -1 with errno set for
// any other failure (missing file, permissions, a full disk), for the caller's message.
int open_regular_file(const std::filesystem::path& path, int flags, Links links, mode_t mode = 0644);

// The whole of a regular file. Throws InputError naming the path when it cannot be opened
// (missing, a link with Links::refuse, not a regular file) and std::runtime_error when a
// read fails.
std::string read_regular_file(const std::filesystem::path& path, Links links);

}  // namespace pois
