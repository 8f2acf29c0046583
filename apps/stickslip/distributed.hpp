// Chunks of work over MPI processes (Open MPI; `mpirun -n K stickslip basin ...`), or over
// threads when the program was not started by mpirun (sweep/chunks.hpp).
//
// Rank 0 is the master: it hands chunk numbers to the processes that ask (dynamic load balance:
// a process asks for more when fewer chunks than its threads plus one are queued there),
// receives each finished chunk's bytes, keeps
// the checkpoint, reports progress and, alone, writes the outputs; it computes chunks on its own
// threads too. Every rank's main thread does all of its MPI calls (MPI_THREAD_FUNNELED) and polls
// with MPI_Iprobe and a 1 ms sleep rather than blocking in MPI_Recv, which spins a core in Open
// MPI and would take it from the computing threads. The results do not depend on K, the thread
// count or the order in which chunks finish: a chunk's bytes depend on its number alone.
//
// Bad input ends the job the same way on any rank and at any moment: every process runs the
// command's checks before any work (check_on_every_process), rank 0 opens the checkpoint before
// any chunk is handed out, and a chunk that throws is reported to rank 0, which stops handing out
// chunks; then the processes agree on the first failure (the lowest rank's), every one calls
// MPI_Finalize, and rank 0 alone prints its one line and exits with status 2 (InputError) or 1
// (anything else), the job's status; the others exit quietly. No MPI_Abort, so no banner of it;
// mpirun still adds its notice that a process exited with a non-zero status unless it runs with
// -q (--quiet), which no process can change.
//
// Without MPI in the build (STICKSLIP_MPI=OFF), a run started by mpirun with more than one process
// is refused with an error that says so.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "stickslip/sweep/chunks.hpp"

namespace stickslip::cli {

/// True on the process that writes outputs (rank 0, or the only process).
bool is_output_rank();
/// The number of processes (1 without mpirun).
int process_count();

/// Run a command's checks (everything that can refuse its input, before any work) on every
/// process. Without mpirun: `checks()`. Under mpirun each process runs them, then starts MPI, and
/// the processes agree: if they threw on any process, the job ends (the file comment) with the
/// message of the lowest rank that failed, printed once by rank 0 (this throws it there; the
/// other processes exit). A build without MPI refuses to run as several processes here.
void check_on_every_process(const std::function<void()>& checks);

/// --checkpoint and --resume of basin and map: --resume needs --checkpoint, and the checkpoint
/// folder must not be --out or inside it (the output replaces that folder as a whole).
/// @throws InputError.
void check_checkpoint_option(const std::string& checkpoint, bool resume, const std::string& out);

/// Run chunks 0..n-1 over the processes and their threads. On rank 0 the bytes of every chunk in
/// chunk order; on the other ranks an empty vector (they have nothing to write). Starts MPI if
/// check_on_every_process did not, and finalises it (once per process: a command runs it once).
/// A failure (the checkpoint folder refused on rank 0, a chunk that throws on any rank) ends the
/// job as the file comment says: rank 0 throws it, the other processes exit.
std::vector<std::string> run_distributed(std::size_t n, const std::function<std::string(std::size_t)>& compute,
                                         const ChunkRunOptions& options,
                                         const std::function<void(double)>& progress);

/// The threads per process of basin and map: `given` if > 0, else one under mpirun (a process per
/// core), else every core.
int default_threads(int given);

/// A plan's chunks (integrate/basin.hpp: BasinPlan, MapPlan) over the processes and threads, with
/// the whole job's progress and the time left on rank 0 (`label`, silent with `quiet`), the
/// checkpoint folder and --resume. On the ranks that do not write outputs an empty vector.
template <class Plan>
std::vector<std::string> run_plan(const Plan& plan, const std::string& label, bool quiet,
                                  const std::string& checkpoint, bool resume) {
  // On rank 0 the share of the whole job's chunks finished on every process, and the time left.
  Progress progress(label, quiet || !is_output_rank(), /*estimate=*/true);
  ChunkRunOptions co;
  co.threads = plan.options().threads;
  co.checkpoint = checkpoint;
  co.resume = resume;
  co.key = plan.key();
  co.check = [&plan](std::size_t c, const std::string& bytes) { plan.check_chunk(c, bytes); };
  auto chunks = run_distributed(
      plan.chunks(), [&plan](std::size_t c) { return plan.compute_chunk(c); }, co,
      [&progress](double f) { progress.update(f); });
  progress.done();
  return chunks;
}

}  // namespace stickslip::cli
