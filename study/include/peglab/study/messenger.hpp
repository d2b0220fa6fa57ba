#pragma once
// Byte messages between the processes of one suite run (`mpirun -n N peglab suite`):
// rank 0 coordinates, the others run units. The suite runner sees only this interface;
// the MPI implementation lives in distributed/ (peglab::mpi), so no MPI header is needed
// here, and a test can connect a coordinator and workers inside one process.

#include <optional>
#include <string>

namespace peglab {

struct Message {
  int from = -1;
  int tag = 0;
  std::string bytes;
};

class Messenger {
 public:
  virtual ~Messenger() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// The host this process runs on, for messages about it.
  virtual std::string host() const = 0;
  /// Sends bytes to rank `to` (may block until the receiver takes a large message).
  virtual void send(int to, int tag, const std::string& bytes) = 0;
  /// The next message from any rank, or nullopt at once if none has arrived.
  virtual std::optional<Message> poll() = 0;
};

}  // namespace peglab
