#include "host/ba/bundle_adjuster.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>

#include <sys/resource.h>

#include "hls/sba/augment.hpp"
#include "hls/sba/camera_model.hpp"
#include "hls/sba/back_substitution.hpp"
#include "hls/sba/gradients.hpp"
#include "hls/sba/jacobian.hpp"
#include "hls/sba/normal_blocks.hpp"
#include "hls/sba/opencv_camera.hpp"
#include "hls/sba/projection_error.hpp"
#include "hls/sba/reduced_rhs.hpp"
#include "hls/sba/robust_loss.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "hls/sba/sba_cycle_model.hpp"
#include "hls/sba/v_inverse.hpp"
#include "hls/sba/y_blocks.hpp"
#include "host/ba/auto_solver.hpp"
#include "host/ba/hw_model.hpp"
#include "host/ba/parallel_schur.hpp"
#include "host/ba/parallel_steps.hpp"
#include "host/ba/sba_kernels.hpp"
#include "host/common/errors.hpp"
#include "host/common/number_text.hpp"
#include "host/device/back_sub_top.hpp"
#include "host/device/e_rhs_top.hpp"
#include "host/device/s_tile_top.hpp"
#include "host/device/v_inverse_top.hpp"
#include "host/device/camera_blocks_top.hpp"
#include "host/device/design_memory.hpp"
#include "host/device/jacobian_top.hpp"
#include "host/device/pcg_top.hpp"
#include "host/device/point_blocks_top.hpp"
#include "host/device/y_blocks_top.hpp"

namespace lmhls::ba {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

template <int C>
using Mx = HostMaximaFor<C>;

// Host time is kept per step of Algorithm 1 (sba::SbaStep, named by sba_step_name) and for the model
// reduction of the step control (model_cost).
constexpr int kModelCostStep = sba::kSbaSteps;
constexpr int kHostSteps = sba::kSbaSteps + 1;

// What one LM step moves through a device step's shipped top, and its modeled time over the part's link.
template <class Device>
TopUse top_use(const device::PartSpec& part, const Device& d, const device::TransferBytes& moved) {
  TopUse u;
  u.top = d.top().name;
  u.calls = d.calls();
  u.to_device_bytes = moved.to_device;
  u.from_device_bytes = moved.from_device;
  u.transfer_ms = 1e3 * (device::host_link_seconds(part, moved.to_device) + device::host_link_seconds(part, moved.from_device));
  u.call_overhead_ms = 1e3 * part.call_overhead_s * u.calls;
  return u;
}
template <class Device>
TopUse top_use(const device::PartSpec& part, const Device& d) {
  return top_use(part, d, d.bytes_per_run());
}

template <class T, class Camera>
class Adjuster {
 public:
  static constexpr int C = Camera::kParams;  // parameters per camera
  Adjuster(const BalProblem& p, const BaOptions& o) : prob_(p), opt_(o) {}

  BaResult run(const IterationCallback& cb) {
    const auto t_start = Clock::now();
    BaResult res;
    // The solver: over free parameters matrix-free when asked, else CHOLMOD's on the tiles
    // (reduced_solver.hpp); otherwise the one asked for, or auto's choice, which needs the pairs and their
    // term counts only. The term lists (the largest part of the layout) are built only for a solver that
    // forms S.
    const bool on_top = opt_.device.backend != device::Backend::kTemplate;
    if (opt_.solver == SolverKind::kMatrixFree && on_top)
      fail(ExitCode::kUsage, std::string("--solver matrix-free forms no S tiles, so --backend ") +
                                 device::backend_name(opt_.device.backend) +
                                 " (the SBA tops from V*^-1 to the back substitution) have nothing to run: use --solver pcg, sparse or dense with it");
    const std::string conflict = jacobian_backend_conflict(opt_);
    if (!conflict.empty()) fail(ExitCode::kUsage, conflict);
    if (on_top && !std::is_same<Camera, sba::BalCamera>::value)
      fail(ExitCode::kUsage, std::string("--backend ") + device::backend_name(opt_.device.backend) +
                                 ": the shipped tops take BAL cameras (9 parameters: rotation, translation, f, k1, k2), "
                                 "this problem's camera model has " + std::to_string(C) +
                                 " (principal point, two focal lengths, four distortion terms): use --backend template");
    const bool may_skip_terms = !on_top && (opt_.solver == SolverKind::kMatrixFree ||
                                            (opt_.solver == SolverKind::kAuto && opt_.free.identity()));
    vis_ = build_visibility(prob_, may_skip_terms ? TermLists::kCountOnly : TermLists::kBuild,
                            PointOrder::kByFirstCamera);
    if (opt_.solver == SolverKind::kAuto && opt_.free.identity()) auto_ = auto_choice(vis_, on_top);
    const SolverKind kind = !opt_.free.identity()            ? (opt_.solver == SolverKind::kMatrixFree
                                                                    ? SolverKind::kMatrixFree
                                                                    : SolverKind::kSparse)
                            : opt_.solver == SolverKind::kAuto ? auto_.kind
                                                               : opt_.solver;
    tiles_ = solver_uses_tiles(kind);
    if (tiles_) list_terms(vis_);
    const int m = vis_.m, n = vis_.n, nnz = vis_.nnz;
    if (m > Mx<C>::kCameras || n > Mx<C>::kPoints || nnz > Mx<C>::kObs || vis_.num_pairs() > Mx<C>::kPairs ||
        static_cast<long long>(vis_.num_terms()) > Mx<C>::kTerms)
      fail(ExitCode::kInputMalformed, "problem too large for the kernels (" + std::to_string(m) + " cameras, " +
                                          std::to_string(n) + " points, " + std::to_string(nnz) + " observations)");
    const std::string free_wrong = free_parameters_violation(opt_.free, m);
    if (!free_wrong.empty()) fail(ExitCode::kInputMalformed, "free parameters: " + free_wrong);
    alloc();
    for (int o = 0; o < nnz; ++o) {
      meas_[2 * o] = T(prob_.observations[2 * vis_.file_obs[o]]);
      meas_[2 * o + 1] = T(prob_.observations[2 * vis_.file_obs[o] + 1]);
    }
    for (std::size_t k = 0; k < cams_.size(); ++k) cams_[k] = T(prob_.cameras[k]);
    for (int i = 0; i < vis_.n; ++i)
      for (int c = 0; c < 3; ++c) pts_[3 * i + c] = T(prob_.points[3 * static_cast<std::size_t>(vis_.point_file[i]) + c]);
    res.backend = device::backend_name(opt_.device.backend);
    if (opt_.device.backend != device::Backend::kTemplate) {
      s_tiles_on_top_.emplace(opt_.device, device::STileLayout{vis_.m, vis_.cam_ptr, vis_.pair_cam, vis_.pair_ptr,
                                                               vis_.term_y, vis_.term_w});
      back_sub_on_top_.emplace(opt_.device,
                               device::BackSubLayout{vis_.m, vis_.n, vis_.point_ptr, vis_.point_obs, vis_.obs_camera});
      v_inverse_on_top_.emplace(opt_.device, vis_.n);
      // The records, W and Y stay on the board when the part's memory holds them beside the tops' other
      // arrays, by the decision the hardware model reports (hw_model.fit.ddr_resident); else they go
      // through the host on every call.
      const device::PartSpec part = device::part_spec(opt_.device.part);
      const device::Placement placement =
          device::sba_design_memory(sizeof(T) == 4, opt_.device.part, static_cast<long>(vis_.nnz), opt_.device.board_memory_bytes,
                                    device::resident_ranges(part))
                  .resident
              ? device::Placement::kBoard
              : device::Placement::kHost;
      res.kept_on_board = placement == device::Placement::kBoard;
      // On a board, a design whose connectivity splits a resident pair is refused now, before any call.
      if (opt_.device.backend == device::Backend::kXrt && res.kept_on_board)
        device::check_shared_banks(opt_.device, device::resident_argument_pairs(sizeof(T) == 4, opt_.device.part));
      jacobian_on_top_.emplace(opt_.device, device::CameraRunLayout{vis_.m, vis_.cam_ptr, vis_.obs_point}, meas_.data(),
                               placement);
      res.jacobian_use = top_use(part, *jacobian_on_top_);
      records_ = jacobian_on_top_->new_records();
      cand_records_ = jacobian_on_top_->new_records();
      camera_blocks_on_top_.emplace(opt_.device, device::CameraRunLayout{vis_.m, vis_.cam_ptr, vis_.obs_point}, placement);
      // It reads the records the linearisation top left on the board (linearize).
      res.camera_blocks_use = top_use(part, *camera_blocks_on_top_, camera_blocks_on_top_->bytes_per_run_from_records());
      point_blocks_on_top_.emplace(opt_.device, device::PointRunLayout{vis_.n, vis_.point_ptr, vis_.point_obs});
      res.point_blocks_use = top_use(part, *point_blocks_on_top_);
      y_on_top_.emplace(opt_.device, device::CameraRunLayout{vis_.m, vis_.cam_ptr, vis_.obs_point}, placement);
      res.v_inverse_use = top_use(part, *v_inverse_on_top_);
      e_rhs_on_top_.emplace(opt_.device, device::CameraRunLayout{vis_.m, vis_.cam_ptr, vis_.obs_point});
      res.y_use = top_use(part, *y_on_top_, y_on_top_->bytes_per_run_resident());
      res.s_tile_use = top_use(part, *s_tiles_on_top_);
      res.e_rhs_use = top_use(part, *e_rhs_on_top_, e_rhs_on_top_->bytes_per_run_resident(y_on_top_->y_words()));
      res.back_sub_use = top_use(part, *back_sub_on_top_);
      // The reduced solve on the part's PCG top when the run solves by PCG and the part has one (else on
      // the host, as the direct solvers are); a problem over the top's maxima fails here, naming them.
      if (kind == SolverKind::kPcg && opt_.free.identity() && device::pcg_top_or_null(sizeof(T) == 4, opt_.device.part)) {
        pcg_on_top_.emplace(opt_.device, vis_.m, vis_.pair_cam, vis_.diag_pair);
        res.pcg_use = top_use(part, *pcg_on_top_);
      }
    }
    res.threads = opt_.threads > 0 ? opt_.threads : hardware_threads();
    pool_ = std::make_unique<WorkerPool>(res.threads);
    steps_ = std::make_unique<ParallelSteps<T, Camera>>(vis_, *pool_);
    // The reduced solve: over the per-image vectors (the solver chosen), or over the free parameters when
    // some are shared or held (reduced_solver.hpp: matrix-free PCG on P^T S P when asked, else CHOLMOD).
    const FreeParameters* free = opt_.free.identity() ? nullptr : &opt_.free;
    solver_ = std::make_unique<ReducedSolver<T, C>>(kind, vis_, opt_.pcg, pool_.get(), free);
    if (!free) {
      res.solver = solver_name(kind);
      res.solver_reason = opt_.solver == SolverKind::kAuto ? "auto: " + auto_.why : "requested";
    } else {
      res.solver = solver_name(kind);
      const std::string over = std::to_string(opt_.free.count) + " free camera parameters of " +
                               std::to_string(C * m) + " (intrinsics shared by images of one camera, or held), ";
      res.solver_reason = kind == SolverKind::kMatrixFree
                              ? "matrix-free: " + over +
                                    "PCG on the reduced system over them without S, block-Jacobi on their groups"
                              : "sparse: " + over + "the reduced system over them factored by CHOLMOD";
    }
    if (opt_.on_solver) opt_.on_solver(res.solver, res.solver_reason);
    res.pairs = vis_.num_pairs();
    res.terms = vis_.num_terms();
    if (std::is_same<Camera, sba::BalCamera>::value) fill_hw_model<T>(vis_, opt_.device.part, res);  // the tops' model: BAL cameras
    res.setup_time_s = seconds_since(t_start);

    // A value that is not finite in T is refused before any cost is evaluated: it need not reach the cost
    // (a camera with t_z = inf projects every point to 0, a finite cost), and an adjustment that carried it
    // along would return a problem no reader accepts.
    res.non_finite_reason = first_non_finite();
    double cost;
    if (res.non_finite_reason.empty() &&
        evaluate(cams_.data(), pts_.data(), err_.data(), records_, &cost) != sba::SbaStatus::kOk)
      res.non_finite_reason = "the cost at the initial parameters is not finite (a point at a camera centre, or residuals too "
                               "large to square and sum)";
    if (!res.non_finite_reason.empty()) {
      res.status = BaStatus::kNonFinite;
      res.initial_cost = res.final_cost = std::nan("");
      return finish(res, t_start);
    }
    linearize();
    res.initial_cost = cost;
    double radius = opt_.initial_radius, decrease = 2.0;
    res.status = BaStatus::kMaxIterations;
    const double gmax0 = gradient_max();
    if (gmax0 <= opt_.gradient_tolerance) res.status = BaStatus::kConvergedGradient;
    for (int it = 1; it <= opt_.max_iterations && res.status == BaStatus::kMaxIterations; ++it) {
      const auto t_it = Clock::now();
      IterationRecord rec;
      rec.iteration = it;
      rec.radius = radius;
      double new_cost = 0, model = 0;
      step_cg_ = 0;
      const bool solved = compute_step(T(1.0 / radius), it, res);
      rec.linear_iterations = step_cg_;
      res.linear_iterations += rec.linear_iterations;
      bool ok = solved;
      if (ok) {
        // candidate = current + delta
        for (std::size_t k = 0; k < cams_.size(); ++k) cand_cams_[k] = cams_[k] + da_[k];
        for (std::size_t k = 0; k < pts_.size(); ++k) cand_pts_[k] = pts_[k] + db_[k];
        double c;
        timed(sba::kStepProjection, [&] {
          ok = evaluate(cand_cams_.data(), cand_pts_.data(), cand_err_.data(), cand_records_, &c) == sba::SbaStatus::kOk;
        });
        new_cost = c;
        timed(kModelCostStep, [&] { model = model_reduction(); });
      }
      rec.solve_failed = !solved;
      rec.step_norm = solved ? std::sqrt(step_norm2(solver_->free_step())) : 0.0;  // no step when V* or S was not SPD
      const double rho = (ok && model > 0) ? (cost - new_cost) / model : -1.0;
      rec.rho = rho;
      rec.accepted = ok && std::isfinite(new_cost) && rho > opt_.min_relative_decrease;
      const double old_cost = cost;
      if (ok) rec.cost_change = old_cost - new_cost;
      if (rec.accepted) {
        cams_.swap(cand_cams_);
        pts_.swap(cand_pts_);
        err_.swap(cand_err_);
        records_.swap(cand_records_);
        cost = new_cost;
        linearize();
        ++res.successful;
        const double f = 1.0 - std::pow(2.0 * rho - 1.0, 3);
        radius = std::min(opt_.max_radius, radius / std::max(1.0 / 3.0, f));
        decrease = 2.0;
      } else {
        radius /= decrease;
        decrease *= 2.0;
      }
      // Termination tests in Ceres's order: parameter, function (both on the evaluated candidate, accepted
      // or not), gradient (at the current point), radius.
      if (ok && rec.step_norm <= opt_.parameter_tolerance * (std::sqrt(param_norm2()) + opt_.parameter_tolerance))
        res.status = BaStatus::kConvergedParameter;
      else if (ok && std::isfinite(new_cost) && std::abs(old_cost - new_cost) <= opt_.function_tolerance * old_cost)
        res.status = BaStatus::kConvergedFunction;
      else if (gradient_max() <= opt_.gradient_tolerance)
        res.status = BaStatus::kConvergedGradient;
      else if (radius < opt_.min_radius)
        res.status = BaStatus::kFailed;
      rec.cost = cost;
      rec.gradient_max = gradient_max();
      rec.iteration_time_s = seconds_since(t_it);
      rec.total_time_s = seconds_since(t_start);
      res.iterations = it;
      res.log.push_back(rec);
      if (cb) cb(rec);
    }
    res.final_cost = cost;
    return finish(res, t_start);
  }

 private:
  template <class F>
  void timed(int step, F&& f) {
    const auto t0 = Clock::now();
    f();
    host_time_[step] += seconds_since(t0);
  }

  void alloc() {
    const std::size_t m = vis_.m, n = vis_.n, nnz = vis_.nnz, pairs = vis_.num_pairs();
    meas_.resize(2 * nnz);
    pred_.resize(2 * nnz);
    err_.resize(2 * nnz);
    cand_err_.resize(2 * nnz);
    // With S tiles, A (18) and B (6 words per observation) are needed only from the Jacobian to U, V, W
    // and the gradients (linearize); Y (27) only from y_blocks on (compute_step), which comes after. So A
    // and B live in Y's storage: 24 of its 27 words per observation. The matrix-free solve forms neither W
    // nor Y: it reads A and B every step, and W_'s storage holds them in point order (24 words).
    W_.resize(static_cast<std::size_t>(tiles_ ? sba::w_block(C) : sba::j_block(C)) * nnz);
    Y_.resize(static_cast<std::size_t>(tiles_ ? sba::w_block(C) : sba::j_block(C)) * nnz);
    A_ = Y_.data();
    B_ = Y_.data() + static_cast<std::size_t>(sba::a_block(C)) * nnz;
    cams_.resize(C * m);
    cand_cams_.resize(C * m);
    U_.resize(C * C * m);
    Us_.resize(C * C * m);
    ea_.resize(C * m);
    e_.resize(C * m);
    da_.resize(C * m);
    pts_.resize(3 * n);
    cand_pts_.resize(3 * n);
    V_.resize(sba::kVBlock * n);
    Vs_.resize(sba::kVBlock * n);
    Vi_.resize(sba::kVBlock * n);
    eb_.resize(3 * n);
    db_.resize(3 * n);
    if (!tiles_) tb_.resize(3 * n);
    if (tiles_) S_.resize(C * C * pairs);
  }

  // The cost at cams and pts, and the errors (err) or, on the tops, the Jacobian records (records) the
  // linearisation at that point takes: the evaluation top writes them in the same pass (jacobian_top.hpp).
  sba::SbaStatus evaluate(const T* cams, const T* pts, T* err, device::ResidentArray<AxiWord512<T>>& records, double* cost) {
    if (jacobian_on_top_ && tiles_) return jacobian_on_top_->run(cams, pts, opt_.loss, T(opt_.loss_scale), records, cost);
    const sba::SbaStatus st = sba::projection_error<T, Mx<C>::kCameras, Mx<C>::kPoints, Mx<C>::kObs, Kintex7Fpu200<sba::CostSum>, Camera>(
        vis_.m, vis_.n, vis_.cam_ptr.data(), vis_.obs_point.data(), cams, pts, meas_.data(), pred_.data(), err,
        cost);
    if (opt_.loss == RobustLoss::kNone) return st;
    // A robust loss grows slower than the square: an overflowing squared sum of finite errors can still
    // have a finite robust cost (robust_cost checks its own sum).
    if (st != sba::SbaStatus::kOk && st != sba::SbaStatus::kCostOverflow) return st;
    return sba::robust_cost<T, Mx<C>::kObs>(vis_.nnz, err, opt_.loss, T(opt_.loss_scale), cost);
  }

  // Jacobian and everything that depends only on it (Algorithm 1, lines 3-5).
  void linearize() {
    const int nnz = vis_.nnz;
    // On the tops, the evaluation of this point wrote the records the camera-blocks top reads: no A or B here.
    if (jacobian_on_top_ && camera_blocks_on_top_ && tiles_) {
      timed(sba::kStepCameraBlocks,
            [&] { camera_blocks_on_top_->run_records(records_, U_.data(), W_.data(), ea_.data()); });
      timed(sba::kStepPointBlocks,
            [&] { point_blocks_on_top_->run(camera_blocks_on_top_->point_terms(), V_.data(), eb_.data()); });
      return;
    }
    timed(sba::kStepJacobian, [&] {
      steps_->jacobian(cams_.data(), pts_.data(), opt_.jacobian, A_, B_);
      // Robust loss: eps, A, B weighted by sqrt(rho') in place (err_ is not read again before the next
      // evaluation replaces it).
      if (opt_.loss != RobustLoss::kNone)
        sba::robust_weights<T, Mx<C>::kObs, C>(nnz, opt_.loss, T(opt_.loss_scale), err_.data(), A_, B_);
    });
    // Matrix-free, W's place holds A and B in point order (the products' stream) instead of W.
    timed(sba::kStepCameraBlocks, [&] {
      if (camera_blocks_on_top_ && tiles_)
        camera_blocks_on_top_->run(A_, B_, err_.data(), U_.data(), W_.data(), ea_.data());
      else
        steps_->camera_blocks(A_, B_, err_.data(), U_.data(), tiles_ ? W_.data() : nullptr, ea_.data());
      if (!tiles_) steps_->point_order(A_, B_, W_.data());
    });
    timed(sba::kStepPointBlocks, [&] {
      if (point_blocks_on_top_ && tiles_)
        point_blocks_on_top_->run(camera_blocks_on_top_->point_terms(), V_.data(), eb_.data());
      else
        steps_->point_blocks(B_, err_.data(), V_.data(), eb_.data());
    });
  }

  // auto's switch (auto_solver.hpp): from the matrix-free layout (A and B kept, no W, Y or S) to the tile
  // layout of CHOLMOD, at LM step `step`. The current point is evaluated and linearised again in the new
  // layout (its residuals, which linearize weights in place under a robust loss, first), so from here the
  // run is the sparse solver's on the same point, to the bit.
  void switch_to_sparse(int step, BaResult& res) {
    for (std::vector<T>* v : {&W_, &Y_, &tb_}) std::vector<T>().swap(*v);
    list_terms(vis_);
    tiles_ = true;
    W_.resize(static_cast<std::size_t>(sba::w_block(C)) * vis_.nnz);
    Y_.resize(static_cast<std::size_t>(sba::w_block(C)) * vis_.nnz);
    A_ = Y_.data();
    B_ = Y_.data() + static_cast<std::size_t>(sba::a_block(C)) * vis_.nnz;
    S_.resize(static_cast<std::size_t>(C * C) * vis_.num_pairs());
    solver_ = std::make_unique<ReducedSolver<T, C>>(SolverKind::kSparse, vis_, opt_.pcg, pool_.get(), nullptr);
    double cost;
    timed(sba::kStepProjection, [&] { evaluate(cams_.data(), pts_.data(), err_.data(), records_, &cost); });
    linearize();
    res.solver = solver_name(SolverKind::kSparse);
    res.solver_reason += "; " + auto_switch_reason(auto_, step, cg_used_);
    auto_.break_even = 0;
    if (opt_.on_solver) opt_.on_solver(res.solver, res.solver_reason);
  }

  // The matrix-free solve of step `step` within auto's budget (when auto runs it): the CG iterations this
  // step may take before the factorisation would have been cheaper, counted over the steps so far.
  int matrix_free_cap() const {
    if (!(auto_.break_even > 0)) return opt_.pcg.max_iterations;
    const long budget = static_cast<long>(auto_.break_even * (mf_steps_ + 1)) - cg_used_;
    return static_cast<int>(std::max(0L, std::min<long>(budget, opt_.pcg.max_iterations)));
  }

  // Algorithm 1, lines 6-13 for damping mu, at LM step `step`; adds its CG iterations to step_cg_. False if
  // V* or S is not positive definite.
  bool compute_step(T mu, int step, BaResult& res) {
    ReducedSolver<T, C>& solver = *solver_;
    const int m = vis_.m, n = vis_.n;
    // Ceres's clamp [1e-6, 1e32]; float cannot hold 1e32 squared-pixel scales times mu, so its bound is 1e30.
    // A damped diagonal that still overflows makes V* non-finite: v_inverse reports it, the step is rejected
    // and the shrinking radius ends the run (status "failed").
    const T lo = T(opt_.min_diagonal);
    const T hi = T(sizeof(T) == sizeof(float) ? std::min(opt_.max_diagonal, 1e30) : opt_.max_diagonal);
    // Line 6 on the host, for the blocks no top damps: the inverse top damps V as it reads it, the S-tile top
    // U as it loads a row (augment.hpp, damped_diagonal), so on the tops neither U* nor V* is formed here.
    const sba::Damping<T> damping{mu, opt_.damping, lo, hi};
    const bool u_on_top = s_tiles_on_top_ && tiles_;
    timed(sba::kStepAugment, [&] {
      if (!u_on_top) sba::augment_blocks<T, Mx<C>::kCameras, C>(m, U_.data(), mu, opt_.damping, lo, hi, Us_.data());
      if (!v_inverse_on_top_) sba::augment_blocks<T, Mx<C>::kPoints, 3>(n, V_.data(), mu, opt_.damping, lo, hi, Vs_.data());
    });
    bool ok = true;
    timed(sba::kStepVInverse, [&] {
      ok = v_inverse_on_top_ ? v_inverse_on_top_->run(V_.data(), damping, Vi_.data())
                             : sba::v_inverse<T, Mx<C>::kPoints>(n, Vs_.data(), Vi_.data()) == sba::SbaStatus::kOk;
    });
    if (!ok) return false;
    if (!tiles_) {
      const int cap = matrix_free_cap();
      if (cap > 0) {
        timed(sba::kStepReducedRhs, [&] {
          steps_->reduced_rhs_jacobian(ea_.data(), A_, B_, Vi_.data(), eb_.data(), tb_.data(), e_.data());
        });
        timed(sba::kStepSSolve, [&] {
          ok = solver.solve_matrix_free(Us_.data(), A_, B_, Vi_.data(), e_.data(), da_.data(), W_.data(), cap);
        });
        step_cg_ += solver.last_iterations();
        cg_used_ += solver.last_iterations();
        ++mf_steps_;
      }
      const bool over_budget = cap < opt_.pcg.max_iterations && (cap == 0 || (ok && !solver.last_converged()));
      if (!over_budget) {
        if (!ok) return false;
        back_substitute();
        return true;
      }
      switch_to_sparse(step, res);
      return compute_step(mu, step, res);
    }
    timed(sba::kStepY, [&] {
      // W where the camera-blocks top left it on the board; Y stays there for the right-hand side.
      if (y_on_top_)
        y_on_top_->run_resident(camera_blocks_on_top_->w_words(), Vi_.data(), Y_.data());
      else
        steps_->y_blocks(W_.data(), Vi_.data(), Y_.data());
    });
    timed(sba::kStepSTiles, [&] {
      if (s_tiles_on_top_)
        s_tiles_on_top_->run(U_.data(), damping, Y_.data(), W_.data(), S_.data());
      else if (pool_->threads() > 1)
        parallel_s_tiles<T, C>(vis_, *pool_, Us_.data(), Y_.data(), W_.data(), S_.data());
      else
        sba::s_tile_engine<T, Mx<C>::kCameras, Mx<C>::kObs, Mx<C>::kPairs, Mx<C>::kTerms, C>(
            m, vis_.num_pairs(), vis_.pair_cam.data(), vis_.pair_ptr.data(), vis_.term_y.data(),
            vis_.term_w.data(), Us_.data(), Y_.data(), W_.data(), S_.data());
    });
    timed(sba::kStepReducedRhs, [&] {
      if (e_rhs_on_top_)
        e_rhs_on_top_->run_resident(ea_.data(), y_on_top_->y_words(), eb_.data(), e_.data());
      else
        steps_->reduced_rhs(ea_.data(), Y_.data(), eb_.data(), e_.data());
    });
    timed(sba::kStepSSolve, [&] {
      if (pcg_on_top_) {
        sba::PcgReport<T> rep{};
        ok = pcg_on_top_->run(S_.data(), e_.data(), T(opt_.pcg.tolerance), opt_.pcg.max_iterations,
                              T(opt_.pcg.model_tolerance), da_.data(), &rep) == sba::SbaStatus::kOk &&
             std::all_of(da_.begin(), da_.begin() + sba::kCnp * static_cast<long>(vis_.m),
                         [](T x) { return std::isfinite(static_cast<double>(x)); });
        step_cg_ += rep.iterations;
      } else {
        ok = solver.solve(S_.data(), e_.data(), da_.data());
        step_cg_ += solver.last_iterations();
      }
    });
    if (!ok) return false;
    back_substitute();
    return true;
  }

  void back_substitute() {
    timed(sba::kStepBackSubstitution, [&] {
      if (back_sub_on_top_)
        back_sub_on_top_->run(W_.data(), Vi_.data(), eb_.data(), da_.data(), db_.data());
      else if (tiles_)
        steps_->back_substitution(W_.data(), Vi_.data(), eb_.data(), da_.data(), db_.data());
      else
        steps_->back_substitution_point_order(W_.data(), Vi_.data(), eb_.data(), da_.data(), db_.data());
    });
  }

  // delta . g - |J delta|^2 / 2 (g = J^T eps), in double. Matrix-free, from A and B themselves, in point
  // order (W_'s storage, as linearize put them): |J delta|^2 = sum_ij |A_ij da_j + B_ij db_i|^2. With S
  // tiles A and B are gone by now (Y took their storage), so from the blocks of J^T J:
  // sum_j da_j^T U_j da_j + 2 sum_ij da_j^T W_ij db_i + sum_i db_i^T V_i db_i.
  double model_reduction() const {
    double dg = 0, jd = 0;
    for (std::size_t k = 0; k < da_.size(); ++k) dg += double(da_[k]) * double(ea_[k]);
    for (std::size_t k = 0; k < db_.size(); ++k) dg += double(db_[k]) * double(eb_[k]);
    if (!tiles_) {
      for (int i = 0; i < vis_.n; ++i) {
        const T* y = &db_[3 * static_cast<std::size_t>(i)];
        for (int k = vis_.point_ptr[i]; k < vis_.point_ptr[i + 1]; ++k) {
          const T* a = W_.data() + sba::j_block(C) * static_cast<std::size_t>(k);
          const T* b = a + sba::a_block(C);
          const T* x = &da_[C * static_cast<std::size_t>(vis_.point_cam[k])];
          for (int r = 0; r < 2; ++r) {
            double s = 0;
            for (int c = 0; c < C; ++c) s += double(a[C * r + c]) * double(x[c]);
            for (int c = 0; c < 3; ++c) s += double(b[3 * r + c]) * double(y[c]);
            jd += s * s;
          }
        }
      }
      return dg - 0.5 * jd;
    }
    for (int j = 0; j < vis_.m; ++j) jd += quadratic<C>(&U_[C * C * j], &da_[C * j]);
    for (int i = 0; i < vis_.n; ++i) jd += quadratic<3>(&V_[sba::kVBlock * i], &db_[3 * i]);
    for (int o = 0; o < vis_.nnz; ++o) {
      const T* w = &W_[sba::w_block(C) * o];
      const T* x = &da_[C * vis_.obs_camera[o]];
      const T* y = &db_[3 * vis_.obs_point[o]];
      double s = 0;
      for (int r = 0; r < C; ++r)
        s += double(x[r]) * (double(w[3 * r]) * double(y[0]) + double(w[3 * r + 1]) * double(y[1]) +
                             double(w[3 * r + 2]) * double(y[2]));
      jd += 2 * s;
    }
    return dg - 0.5 * jd;
  }
  // The objective at `p` in double: 1/2 sum rho(|eps|^2) (bal_cost for plain least squares).
  double objective(const BalProblem& p) const { return bal_cost(p, opt_.loss, opt_.loss_scale); }

  template <int N>
  static double quadratic(const T* M, const T* x) {
    double s = 0;
    for (int r = 0; r < N; ++r)
      for (int c = 0; c < N; ++c) s += double(x[r]) * double(M[N * r + c]) * double(x[c]);
    return s;
  }

  // The stopping tests' norms are of the parameters optimised: with free parameters (shared or held),
  // the gradient P^T eps_a, the step d_theta and theta (one copy of each free parameter), not the
  // per-image vectors that repeat them.
  double gradient_max() const {
    double g = 0;
    if (opt_.free.identity()) {
      for (T v : ea_) g = std::max(g, std::abs(double(v)));
    } else {
      std::vector<double> gt(opt_.free.count);
      sum_copies(opt_.free, ea_.data(), gt.data());
      for (double v : gt) g = std::max(g, std::abs(v));
    }
    for (T v : eb_) g = std::max(g, std::abs(double(v)));
    return g;
  }
  // free_step: d_theta of a solve over free parameters, empty otherwise (then d_a is the step).
  double step_norm2(const std::vector<double>& free_step) const {
    double s = 0;
    if (!opt_.free.identity())
      for (double v : free_step) s += v * v;
    else
      for (T v : da_) s += double(v) * double(v);
    for (T v : db_) s += double(v) * double(v);
    return s;
  }
  double param_norm2() const {
    double s = 0;
    if (opt_.free.identity()) {
      for (T v : cams_) s += double(v) * double(v);
    } else {
      std::vector<double> theta(opt_.free.count, 0.0);
      for (std::size_t r = 0; r < cams_.size(); ++r)
        if (opt_.free.index[r] >= 0) theta[opt_.free.index[r]] = double(cams_[r]);
      for (double v : theta) s += v * v;
    }
    for (T v : pts_) s += double(v) * double(v);
    return s;
  }

  // The first camera parameter, point coordinate or observation that is not finite in T, described; empty
  // when all are. File order, so the message points at the line to look at.
  std::string first_non_finite() const {
    const char* precision = sizeof(T) == sizeof(float) ? "float" : "double";
    const auto describe = [&](const std::string& what, double given) {
      return what + " is " + short_number(given) + (std::isfinite(given) ? std::string(", beyond ") + precision + " range" : "");
    };
    for (std::size_t k = 0; k < cams_.size(); ++k)
      if (!std::isfinite(cams_[k]))
        return describe("camera " + std::to_string(k / C) + " parameter " + std::to_string(k % C), prob_.cameras[k]);
    for (std::size_t k = 0; k < prob_.points.size(); ++k)
      if (!std::isfinite(T(prob_.points[k])))
        return describe("point " + std::to_string(k / 3) + " coordinate " + std::to_string(k % 3), prob_.points[k]);
    for (int o = 0; o < prob_.num_observations; ++o)
      for (int c = 0; c < 2; ++c) {
        const double v = prob_.observations[2 * o + c];
        if (!std::isfinite(T(v))) return describe("observation " + std::to_string(o) + (c ? " y" : " x"), v);
      }
    return "";
  }
  // In float the LM accepts a step when the float cost falls, while the costs reported are the double cost
  // of the start and of the result: the same function, so a user can compare them. Float evaluates the cost
  // to about n eps_float relative where the values are moderate, but not where they are extreme (a rotation
  // of 1e16 rad is off by ~1e9 rad in float, so its sin and cos are unrelated to double's), and then the
  // steps float accepted can raise the double cost. The start is then the better answer by the measure
  // reported: it is returned, and `precision_warning` says why.
  void keep_no_worse_than_start(BaResult& res) const {
    BalProblem start = prob_;
    for (std::vector<double>* v : {&start.cameras, &start.points})
      for (double& x : *v) x = double(T(x));
    const double float_initial = res.initial_cost, float_final = last_accepted(res);
    res.initial_cost = objective(start);
    if (!(res.final_cost > res.initial_cost)) return;
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "float cannot evaluate this problem's cost faithfully: its steps lowered the float cost from %.6e to "
                  "%.6e but raised the double cost from %.6e to %.6e; the start is returned (use --precision double)",
                  float_initial, float_final, res.initial_cost, res.final_cost);
    res.precision_warning = buf;
    res.refined = start;
    res.final_cost = res.initial_cost;
  }
  static double last_accepted(const BaResult& res) {
    double c = res.initial_cost;
    for (const IterationRecord& it : res.log)
      if (it.accepted) c = it.cost;
    return c;
  }

  BaResult& finish(BaResult& res, Clock::time_point t0) {
    res.time_s = seconds_since(t0);
    model_pcg_solve(res);
    for (int s = 0; s < kHostSteps; ++s)
      res.host_step_time_s.emplace_back(s == kModelCostStep ? "model_cost" : sba::sba_step_name(s), host_time_[s]);
    // The per-observation buffers are released before the refined copy of the problem is made, so the
    // copy does not add to the peak.
    for (std::vector<T>* v : {&meas_, &pred_, &err_, &cand_err_, &W_, &Y_, &S_}) std::vector<T>().swap(*v);
    const std::vector<int> point_file = std::move(vis_.point_file);
    vis_ = Visibility();
    res.refined = prob_;
    for (std::size_t k = 0; k < cams_.size(); ++k) res.refined.cameras[k] = double(cams_[k]);
    for (std::size_t i = 0; i < point_file.size(); ++i)
      for (int c = 0; c < 3; ++c) res.refined.points[3 * static_cast<std::size_t>(point_file[i]) + c] = double(pts_[3 * i + c]);
    if (res.status != BaStatus::kNonFinite) res.final_cost = objective(res.refined);
    if (res.status != BaStatus::kNonFinite && !std::is_same<T, double>::value) keep_no_worse_than_start(res);
    struct rusage ru {};
    getrusage(RUSAGE_SELF, &ru);
    res.peak_rss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: kilobytes
    return res;
  }

  const BalProblem& prob_;
  const BaOptions& opt_;
  Visibility vis_;
  std::vector<T> meas_, pred_, err_, cand_err_, W_, Y_;
  T* A_ = nullptr;  // inside Y_ (see alloc)
  T* B_ = nullptr;
  std::vector<T> cams_, cand_cams_, U_, Us_, ea_, e_, da_;
  std::vector<T> pts_, cand_pts_, V_, Vs_, Vi_, eb_, db_;
  std::vector<T> tb_;  // matrix-free: V*^-1 eps_b per point, the point solve e reads
  std::vector<T> S_;
  bool tiles_ = true;  // the solve reads S tiles (all solvers but matrix-free)
  std::optional<device::STileDevice<T>> s_tiles_on_top_;  // set when the S tiles run on a shipped top
  std::optional<device::VInverseDevice<T>> v_inverse_on_top_;  // V*^-1
  std::optional<device::JacobianDevice<T>> jacobian_on_top_;            // the cost and the Jacobian records
  device::ResidentArray<AxiWord512<T>> records_, cand_records_;  // of the current point and of the candidate, on the board
  std::optional<device::CameraBlocksDevice<T>> camera_blocks_on_top_;  // U, W, eps_a and the point terms
  std::optional<device::PointBlocksDevice<T>> point_blocks_on_top_;    // V and eps_b from the point terms
  std::optional<device::YBlocksDevice<T>> y_on_top_;          // the Y blocks
  std::optional<device::ERhsDevice<T>> e_rhs_on_top_;        // the right-hand side
  std::optional<device::BackSubDevice<T>> back_sub_on_top_;  // and the back substitution
  std::optional<device::PcgDevice<T>> pcg_on_top_;           // the reduced solve, on a part with a PCG top
  std::unique_ptr<WorkerPool> pool_;
  std::unique_ptr<ParallelSteps<T, Camera>> steps_;  // the per-observation, per-camera and per-point steps
  std::unique_ptr<ReducedSolver<T, C>> solver_;
  AutoChoice auto_;          // with --solver auto: its choice and, matrix-free, its CG budget (auto_solver.hpp)
  long cg_used_ = 0;         // CG iterations of the matrix-free solves so far
  int mf_steps_ = 0;         // matrix-free solves so far
  int step_cg_ = 0;          // CG iterations of the current LM step (an abandoned matrix-free solve's included)
  double host_time_[kHostSteps] = {};
};

}  // namespace

std::string jacobian_backend_conflict(const BaOptions& o) {
  if (o.device.backend == device::Backend::kTemplate || o.jacobian == sba::JacobianMode::kAnalytic) return "";
  return std::string("--jacobian fd has no shipped top (the linearisation tops compute the analytic Jacobian), so "
                     "--backend ") +
         device::backend_name(o.device.backend) + " cannot run it: use --jacobian analytic with it";
}

const char* status_name(BaStatus s) {
  switch (s) {
    case BaStatus::kConvergedFunction: return "converged_function";
    case BaStatus::kConvergedGradient: return "converged_gradient";
    case BaStatus::kConvergedParameter: return "converged_parameter";
    case BaStatus::kMaxIterations: return "max_iterations";
    case BaStatus::kFailed: return "failed";
    case BaStatus::kNonFinite: return "non_finite";
  }
  return "unknown";
}

BaResult bundle_adjust(const BalProblem& problem, const BaOptions& options, const IterationCallback& cb) {
  switch (problem.camera_model) {
    case CameraModel::kOpencv:
      if (options.use_float) return Adjuster<float, sba::OpencvCamera>(problem, options).run(cb);
      return Adjuster<double, sba::OpencvCamera>(problem, options).run(cb);
    case CameraModel::kOpencvFisheye:
      if (options.use_float) return Adjuster<float, sba::OpencvFisheyeCamera>(problem, options).run(cb);
      return Adjuster<double, sba::OpencvFisheyeCamera>(problem, options).run(cb);
    case CameraModel::kBal: break;
  }
  if (options.use_float) return Adjuster<float, sba::BalCamera>(problem, options).run(cb);
  return Adjuster<double, sba::BalCamera>(problem, options).run(cb);
}

}  // namespace lmhls::ba
