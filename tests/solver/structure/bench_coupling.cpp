// bench_coupling: interaction points per second for IB spreading and interpolation (IB_4) on a
// structure read from a fiber .vtu, on a grid of spacing h around it; also the time of one
// nodal elastic force evaluation and of the L2 projection, and the share of a full IBFE step
// (midpoint rule, Table 2 activation at t = 2 s, water-like fluid of viscosity 0.01 Pa s in a
// no-slip box 4 cells around the stomach) spent in structure forces, coupling and fluid.
//   bench_coupling STRUCTURE.vtu H [H ...]      (H in metres)
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "libsolver/activation/activation_schedule.hpp"
#include "libsolver/coupling/ibfe_coupling.hpp"
#include "libsolver/coupling/interaction_points.hpp"
#include "libsolver/coupling/l2_projection.hpp"
#include "libsolver/coupling/mac_interaction.hpp"
#include "libsolver/structure/elastic_model.hpp"

using namespace gisim;
using namespace gisim::solver;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_coupling STRUCTURE.vtu H [H ...]\n");
    return 2;
  }
  try {
    const StructureMesh s = read_structure_vtu(argv[1]);
    ElasticModel model(s.mesh.nodes, s.mesh.tets, s.fiber, element_materials(s, MaterialTable{}));
    const geom::Points3& X = s.mesh.nodes;
    std::printf("bench-coupling: %ld tets, %ld nodes, %d threads\n",
                static_cast<long>(X.rows() ? s.mesh.tets.rows() : 0), static_cast<long>(X.rows()),
                omp_get_max_threads());
    // A deformed state: 2% uniform stretch with fibers at lambda 0.8 (forces are not zero).
    geom::Points3 x = 1.02 * X, f;
    model.set_fiber_rest_lengths(Eigen::VectorXd::Constant(model.element_count(), 0.8));
    const int reps = 5;
    auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r) model.forces(x, f);
    const double t_force = seconds_since(t0) / reps;
    L2Projection projection(s.mesh.tets, X.rows(), model.reference_volumes(), MassKind::Consistent);
    geom::Points3 density;
    t0 = std::chrono::steady_clock::now();
    const int cg = projection.solve(f, density);
    const double t_project = seconds_since(t0);
    std::printf("  elastic forces: %.4f s per evaluation (%.3g tets/s); L2 projection: %.4f s (%d CG iterations)\n",
                t_force, s.mesh.tets.rows() / t_force, t_project, cg);
    InteractionPoints points(s.mesh.tets, X.rows(), model.reference_volumes());
    for (int a = 2; a < argc; ++a) {
      const double h = std::atof(argv[a]);
      if (!(h > 0)) throw std::runtime_error(std::string("bad grid spacing ") + argv[a]);
      t0 = std::chrono::steady_clock::now();
      points.update(x, h);
      const double t_points = seconds_since(t0);
      Grid g;
      const Eigen::RowVector3d lo = x.colwise().minCoeff(), hi = x.colwise().maxCoeff();
      for (int d = 0; d < 3; ++d) {
        g.lower[d] = lo(d) - 4 * h;
        g.n[d] = static_cast<int>(std::ceil((hi(d) - lo(d)) / h)) + 8;
      }
      g.h = h;
      MacInteraction ib(g, DeltaKernel::IB_4);
      geom::Points3 F, U;
      points.point_forces_from_density(density, F);
      FaceField field;
      field.resize(g);
      t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < reps; ++r) ib.spread(points.positions(), F, field);
      const double t_spread = seconds_since(t0) / reps;
      t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < reps; ++r) ib.interpolate(field, points.positions(), U);
      const double t_interp = seconds_since(t0) / reps;
      const double n = static_cast<double>(points.count());
      std::printf("  h = %.4g m: grid %d x %d x %d, %ld interaction points (%.1f per tet), placement %.4f s\n", h,
                  g.n[0], g.n[1], g.n[2], static_cast<long>(points.count()), n / s.mesh.tets.rows(), t_points);
      std::printf("    spread      %.4f s  %.3g points/s\n", t_spread, n / t_spread);
      std::printf("    interpolate %.4f s  %.3g points/s\n", t_interp, n / t_interp);

      FlowParameters fp;
      fp.grid = g;
      fp.gravity.setZero();
      fp.fluids[0] = fp.fluids[1] = FluidProperties{1000.0, 0.01};
      fp.reinit_interval = 0;
      FlowSolver fluid(fp);
      ElasticModel active(s.mesh.nodes, s.mesh.tets, s.fiber, element_materials(s, MaterialTable{}));
      Eigen::VectorXd lambda;
      ActivationSchedule::load(GISIM_DATA_DIR "/activation_table2.json")
          .element_rest_lengths(s.activation_plane, 2.0, lambda);
      active.set_fiber_rest_lengths(lambda);
      IBFECoupling fsi(fluid, active);
      const double dt = std::min(0.5 * fsi.structure_dt(1000), fluid.compute_dt(1e9).first);
      const int fsi_steps = 3;
      t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < fsi_steps; ++k) fsi.step(dt);
      const double t_step = seconds_since(t0) / fsi_steps;
      const IBFETimes& times = fsi.times();
      const double total = times.structure_forces + times.coupling + times.fluid;
      std::printf("    IBFE step (dt %.3g s): %.3f s; structure forces %.1f%%, coupling %.1f%%, fluid %.1f%%\n", dt,
                  t_step, 100 * times.structure_forces / total, 100 * times.coupling / total,
                  100 * times.fluid / total);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_coupling: %s\n", e.what());
    return 1;
  }
  return 0;
}
