// The study over MPI ranks (`mpirun -n N jeterosion sweep STUDY`): the same pending list on
// every rank, cases dealt round-robin (no dispatcher round trips); ranks > 0 send each finished
// row to rank 0, which writes every file. Without JE_HAVE_MPI, or when no launcher variable is
// set, there is one rank and every call is local.
#include <cstdlib>
#include <string>

#include "app/sweep_parts.hpp"

#ifdef JE_HAVE_MPI
#include <mpi.h>
#endif

namespace je::app {

namespace {
constexpr int kTagRow = 1, kTagDone = 2;
constexpr char kSep = '\x1f';  // ASCII unit separator between the cells of a sent row

[[maybe_unused]] std::string join_cells(int index, const std::vector<std::string>& row) {
  std::string s = std::to_string(index);
  for (auto& c : row) s += kSep + c;
  return s;
}
[[maybe_unused]] std::pair<int, std::vector<std::string>> split_cells(const std::string& s) {
  std::vector<std::string> parts;
  std::string cur;
  for (char ch : s) {
    if (ch == kSep) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  parts.push_back(cur);
  const int index = std::atoi(parts[0].c_str());
  parts.erase(parts.begin());
  return {index, parts};
}
}  // namespace

#ifdef JE_HAVE_MPI
Mpi::Mpi() {
  // Launcher variables, checked before MPI_Init, so a plain run never needs mpirun.
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE") && !std::getenv("PMIX_RANK")) return;
  int inited = 0;
  MPI_Initialized(&inited);
  if (!inited) MPI_Init(nullptr, nullptr);
  on = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
}
Mpi::~Mpi() {
  if (on) MPI_Finalize();
}
int Mpi::max_all(int v) const {
  int r = v;
  if (on) MPI_Allreduce(&v, &r, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return r;
}
void Mpi::bcast(std::vector<int>& v) const {
  if (!on) return;
  int n = int(v.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  v.resize(std::size_t(n));
  if (n) MPI_Bcast(v.data(), n, MPI_INT, 0, MPI_COMM_WORLD);
}
void Mpi::send_row(int index, const std::vector<std::string>& row) const {
  std::string b = join_cells(index, row);
  MPI_Send(b.data(), int(b.size()), MPI_CHAR, 0, kTagRow, MPI_COMM_WORLD);
}
void Mpi::send_done(bool complete) const {
  std::string d = complete ? "done" : "interrupted";
  MPI_Send(d.data(), int(d.size()), MPI_CHAR, 0, kTagDone, MPI_COMM_WORLD);
}
int Mpi::receive(const std::function<void(int, std::vector<std::string>)>& add, bool* complete) const {
  int done = 0;
  while (on) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) break;
    int n = 0;
    MPI_Get_count(&st, MPI_CHAR, &n);
    std::string buf(std::size_t(n), '\0');
    MPI_Recv(buf.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kTagDone) {
      ++done;
      if (buf == "interrupted" && complete) *complete = false;
    } else {
      auto [i, row] = split_cells(buf);
      add(i, std::move(row));
    }
  }
  return done;
}
#else
Mpi::Mpi() = default;
Mpi::~Mpi() = default;
int Mpi::max_all(int v) const { return v; }
void Mpi::bcast(std::vector<int>&) const {}
void Mpi::send_row(int, const std::vector<std::string>&) const {}
void Mpi::send_done(bool) const {}
int Mpi::receive(const std::function<void(int, std::vector<std::string>)>&, bool*) const { return 0; }
#endif

}  // namespace je::app
