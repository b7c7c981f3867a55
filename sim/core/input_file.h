// input_file.h: what mtpsim accepts as an input file, and the size limits it reads within.
//
// Models the check every reader makes before it opens a path a user named: the path must be a regular
// file (links followed). A device such as /dev/zero reads without end, a FIFO blocks until a writer
// comes, a socket cannot be read as a file: each is refused with a message saying what it is. A
// directory is refused except where a format reads folders (EuRoC's mav0), which check for it
// themselves. Ignores: files that change while they are read.
#pragma once

#include <filesystem>
#include <string>

namespace mtp {

// "" when `p` names a regular file; else the problem, e.g. "is a FIFO (named pipe), not a regular file".
std::string regular_file_problem(const std::filesystem::path& p);

}  // namespace mtp
