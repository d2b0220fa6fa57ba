#include "peglab/distributed/mpi_messenger.hpp"

#include <mpi.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include "peglab/core/errors.hpp"

namespace peglab {
namespace {

class MpiMessenger final : public Messenger {
 public:
  MpiMessenger() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    char name[MPI_MAX_PROCESSOR_NAME] = {};
    int length = 0;
    MPI_Get_processor_name(name, &length);
    host_.assign(name, static_cast<std::size_t>(length));
  }
  ~MpiMessenger() override { MPI_Finalize(); }
  MpiMessenger(const MpiMessenger&) = delete;
  MpiMessenger& operator=(const MpiMessenger&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::string host() const override { return host_; }

  void send(int to, int tag, const std::string& bytes) override {
    if (bytes.size() > static_cast<std::size_t>(INT32_MAX)) {
      throw RunError("a message of more than 2 GiB for rank " + std::to_string(to));
    }
    // MPI_Send takes a non-const buffer in MPI-2 headers
    if (MPI_Send(const_cast<char*>(bytes.data()), static_cast<int>(bytes.size()), MPI_BYTE, to, tag,
                 MPI_COMM_WORLD) != MPI_SUCCESS) {
      throw RunError("MPI_Send to rank " + std::to_string(to) + " failed");
    }
  }

  std::optional<Message> poll() override {
    int waiting = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &waiting, &status);
    if (waiting == 0) return std::nullopt;
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    Message m;
    m.from = status.MPI_SOURCE;
    m.tag = status.MPI_TAG;
    m.bytes.resize(static_cast<std::size_t>(count));
    MPI_Recv(m.bytes.data(), count, MPI_BYTE, m.from, m.tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return m;
  }

 private:
  int rank_ = 0, size_ = 1;
  std::string host_;
};

}  // namespace

bool launched_by_mpi() {
  if (const char* forced = std::getenv("PEGLAB_MPI")) return std::strcmp(forced, "0") != 0;
  // OpenMPI's mpirun; PMIx (OpenMPI 4 and 5, srun --mpi=pmix); PMI-1/2 (MPICH's hydra,
  // srun --mpi=pmi2)
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

std::unique_ptr<Messenger> open_mpi_if_launched(int* argc, char*** argv) {
  if (!launched_by_mpi()) return nullptr;
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    throw RunError("MPI_Init_thread failed");
  }
  return std::make_unique<MpiMessenger>();
}

}  // namespace peglab
