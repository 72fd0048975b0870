#pragma once
// What the ranks of `runout study` share besides the file system (study_command.cpp): MPI when a
// launcher started the process, and the lock of the output folder that rank 0 holds for them all.
#include <fcntl.h>
#include <mpi.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include "app/errors.hpp"

namespace runout::app {

// MPI only when a launcher started this process (mpirun/srun set these), so that a plain
// `runout study` needs no MPI run time set up.
inline bool launched_by_mpi() {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"}) {
    if (std::getenv(variable) != nullptr) return true;
  }
  return false;
}

class Ranks {
 public:
  Ranks() {
    if (!launched_by_mpi()) return;
    MPI_Init(nullptr, nullptr);
    active_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~Ranks() {
    if (active_) MPI_Finalize();
  }
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // The largest of every rank's value (the study's exit status). A rank that has run its cases
  // waits here for the others' without spinning: in a blocking collective Open MPI polls at full
  // speed, which takes a core from the ranks still running cases (a study's ranks are usually one a
  // core). So the reduction is started, and tested every tenth of a second.
  int max(int value) const {
    int result = value;
    if (!active_) return result;
    MPI_Request request = MPI_REQUEST_NULL;
    MPI_Iallreduce(&value, &result, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &request);
    for (int done = 0;;) {
      MPI_Test(&request, &done, MPI_STATUS_IGNORE);
      if (done) return result;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  // Rank 0's text, on every rank.
  std::string broadcast(const std::string& text) const {
    if (!active_) return text;
    long long length = static_cast<long long>(text.size());
    MPI_Bcast(&length, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    std::string received = rank_ == 0 ? text : std::string(static_cast<std::size_t>(length), '\0');
    if (length > 0) MPI_Bcast(received.data(), static_cast<int>(length), MPI_CHAR, 0, MPI_COMM_WORLD);
    return received;
  }
  // A rank that cannot go on stops them all rather than leave the others at the barrier.
  [[noreturn]] void abort(int status) const {
    if (active_) MPI_Abort(MPI_COMM_WORLD, status);
    std::exit(status);
  }

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
};

inline std::string host_name() {
  char host[256] = "";
  gethostname(host, sizeof host - 1);
  return host;
}

// OUT/study.lock, held (flock) by the one study that writes into OUT: a second `runout study` on
// the same folder, from another terminal or a job run twice, would otherwise run the same cases
// into the same folders at once. The kernel drops the lock when the process ends, however it ends,
// so a killed study leaves no lock to clear; the file stays, saying who held it last. On a file
// system without locks (Lustre mounted noflock, NFS without its lock daemon) the study goes on
// unlocked and says so: refusing would leave it no way to run where studies run most.
class StudyLock {
 public:
  explicit StudyLock(const std::filesystem::path& folder) {
    const std::filesystem::path file = folder / "study.lock";
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError("cannot open " + file.string() + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      if (error == ENOLCK || error == ENOSYS || error == EOPNOTSUPP) {
        std::cerr << "warning: cannot lock " << file.string() << " (" << std::strerror(error)
                  << ": the file system has no locks); going on unlocked: see that no other study writes into "
                  << folder.string() << "\n";
        return;
      }
      std::string holder;
      std::ifstream(file) >> std::noskipws >> holder;  // one word: pid@host
      ::close(fd_);
      if (error != EWOULDBLOCK) throw InputError("cannot lock " + file.string() + ": " + std::strerror(error));
      throw InputError("another runout study" + (holder.empty() ? "" : " (process " + holder + ")") + " is writing into " +
                       folder.string() + " (it holds " + file.string() +
                       "); wait for it to end, or give this one another -o folder");
    }
    const std::string holder = std::to_string(::getpid()) + "@" + host_name() + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, holder.data(), holder.size(), 0) != static_cast<ssize_t>(holder.size())) {
      // The lock holds either way; only the note of who holds it is missing.
    }
  }
  ~StudyLock() { ::close(fd_); }
  StudyLock(const StudyLock&) = delete;
  StudyLock& operator=(const StudyLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace runout::app
