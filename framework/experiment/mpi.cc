// The runs of an experiment over the ranks of an MPI job (Open MPI from
// Debian; built when CMake finds MPI). Results cross as a few messages per
// run: the run's index and state, then its report's JSON or its error.
#include <cstdlib>
#include <mpi.h>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/experiment.h"

namespace cgda::experiment {
namespace {

constexpr int kTag = 7;

// Started by mpirun (Open MPI), srun (Slurm) or another process manager:
// alone, MPI_Init would start a singleton, which this tool does not need.
bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "SLURM_PROCID"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

void check(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw Error(fmt::format("MPI: {} failed: {}", what, std::string(text, static_cast<std::size_t>(length))));
}

class MpiSpread : public Spread {
 public:
  MpiSpread(int* argc, char*** argv) {
    check(MPI_Init(argc, argv), "MPI_Init");
    check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
    char name[MPI_MAX_PROCESSOR_NAME];
    int length = 0;
    MPI_Get_processor_name(name, &length);
    host_.assign(name, static_cast<std::size_t>(length));
  }
  ~MpiSpread() override { MPI_Finalize(); }

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::string describe() const override { return fmt::format("MPI rank {} of {} on {}", rank_, size_, host_); }

  std::vector<Shipped> gather(std::vector<Shipped> mine) override {
    if (rank_ != 0) {
      unsigned long count = mine.size();
      check(MPI_Send(&count, 1, MPI_UNSIGNED_LONG, 0, kTag, MPI_COMM_WORLD), "MPI_Send");
      for (const Shipped& s : mine) {
        const unsigned long head[3] = {s.job, static_cast<unsigned long>(s.state), s.text.size()};
        check(MPI_Send(head, 3, MPI_UNSIGNED_LONG, 0, kTag, MPI_COMM_WORLD), "MPI_Send");
        check(MPI_Send(s.text.data(), static_cast<int>(s.text.size()), MPI_CHAR, 0, kTag, MPI_COMM_WORLD),
              "MPI_Send");
      }
      return {};
    }
    std::vector<Shipped> all = std::move(mine);
    for (int from = 1; from < size_; ++from) {
      unsigned long count = 0;
      check(MPI_Recv(&count, 1, MPI_UNSIGNED_LONG, from, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
      for (unsigned long k = 0; k < count; ++k) {
        unsigned long head[3] = {};
        check(MPI_Recv(head, 3, MPI_UNSIGNED_LONG, from, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
        Shipped s;
        s.job = static_cast<std::uint32_t>(head[0]);
        s.state = static_cast<Shipped::State>(head[1]);
        s.text.resize(head[2]);
        check(MPI_Recv(s.text.data(), static_cast<int>(head[2]), MPI_CHAR, from, kTag, MPI_COMM_WORLD,
                       MPI_STATUS_IGNORE),
              "MPI_Recv");
        all.push_back(std::move(s));
      }
    }
    return all;
  }

 private:
  int rank_ = 0, size_ = 1;
  std::string host_;
};

}  // namespace

std::unique_ptr<Spread> spread_over_mpi(int* argc, char*** argv) {
  if (!launched_by_mpi()) return nullptr;
  return std::make_unique<MpiSpread>(argc, argv);
}

bool built_with_mpi() { return true; }

}  // namespace cgda::experiment
