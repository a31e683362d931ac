#include "gaits/collocation_optimizer.hpp"

#include "biped/dynamics/robot_model.hpp"
#include "gaits/bezier.hpp"
#include "gaits/collocation_transcription.hpp"
#include "gaits/gait_design_limits.hpp"
#include "gaits/zero_dynamics_gait.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <IpoptConfig.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace biped::gaits {

namespace {

using Ipopt::Index;
using Ipopt::Number;

// The finest mesh a refinement goes to (the gait file's grid_intervals bound).
constexpr int kMaxMeshIntervals = 400;

// The transcription as IPOPT's TNLP, with the Hessian of the Lagrangian from the transcription.
class CollocationNlp : public Ipopt::TNLP {
 public:
  CollocationNlp(const CollocationTranscription& transcription, std::vector<double> start, DesignProgress progress)
      : tr_(transcription), x_(std::move(start)), progress_(std::move(progress)) {}

  const std::vector<double>& solution() const { return x_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = tr_.variables();
    m = tr_.constraints();
    nnz_jac_g = tr_.jacobianNonzeros();
    nnz_h_lag = tr_.hessianNonzeros();
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    tr_.variableBounds(x_l, x_u);
    tr_.constraintBounds(g_l, g_u);
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    if (init_z || init_lambda) return false;  // no multipliers to warm-start from
    if (init_x) std::copy(x_.begin(), x_.begin() + n, x);
    return true;
  }
  bool get_scaling_parameters(Number& obj_scaling, bool& use_x_scaling, Index, Number* x_scaling,
                              bool& use_g_scaling, Index, Number*) override {
    obj_scaling = 1.0;
    use_x_scaling = true;
    use_g_scaling = false;  // the transcription's constraints are scaled to order one
    tr_.variableScales(x_scaling);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    obj_value = tr_.objective(x);
    return std::isfinite(obj_value);
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad_f) override {
    tr_.objectiveGradient(x, grad_f);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    tr_.evaluateConstraints(x, g);
    return std::all_of(g, g + m, [](double v) { return std::isfinite(v); });
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele_jac, Index* i_row, Index* j_col,
                  Number* values) override {
    if (values) {
      tr_.jacobianValues(x, values);
      return std::all_of(values, values + nele_jac, [](double v) { return std::isfinite(v); });
    }
    tr_.jacobianStructure(i_row, j_col);
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index nele_hess,
              Index* i_row, Index* j_col, Number* values) override {
    if (values) {
      tr_.hessianValues(x, obj_factor, lambda, values);
      return std::all_of(values, values + nele_hess, [](double v) { return std::isfinite(v); });
    }
    tr_.hessianStructure(i_row, j_col);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number obj_value, Number inf_pr, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (progress_) progress_(iter, obj_value, inf_pr);
    return true;
  }

 private:
  const CollocationTranscription& tr_;
  std::vector<double> x_;
  DesignProgress progress_;
};

std::string ipoptStatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "success";
    case Ipopt::Solved_To_Acceptable_Level: return "solved to acceptable level";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible problem detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search direction too small";
    case Ipopt::Diverging_Iterates: return "diverging iterates";
    case Ipopt::Maximum_Iterations_Exceeded: return "maximum iterations exceeded";
    case Ipopt::Restoration_Failed: return "restoration failed";
    case Ipopt::Error_In_Step_Computation: return "error in step computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "maximum CPU time exceeded";
    case Ipopt::Invalid_Number_Detected: return "invalid number detected";
    default: return "failure " + std::to_string(static_cast<int>(status));
  }
}

// The options: the exact Jacobian and the (differenced) Lagrangian Hessian, MUMPS, IPOPT's
// adaptive barrier update and the transcription's own scaling of variables and constraints;
// silent (progress goes through the callback). Nothing random.
void setOptions(Ipopt::IpoptApplication& app, const GaitDesignRequest& request) {
  Ipopt::OptionsList& o = *app.Options();
  o.SetStringValue("hessian_approximation", "exact");
  o.SetStringValue("linear_solver", "mumps");
  o.SetStringValue("mu_strategy", "adaptive");
  o.SetStringValue("nlp_scaling_method", "user-scaling");
  o.SetStringValue("sb", "yes");
  // IPOPT relaxes bounds by 1e-8 internally; projecting its answer back onto them would move a
  // joint resting on its limit and break the equalities that depend on it steeply (an output's
  // acceleration by 1e-5 in its scaled units, measured on the nine-link robot).
  o.SetStringValue("honor_original_bounds", "no");
  o.SetIntegerValue("print_level", 0);
  o.SetIntegerValue("max_iter", request.max_evaluations);
  o.SetNumericValue("tol", 1e-8);
  o.SetNumericValue("constr_viol_tol", request.constraint_tolerance);
}

// A start's point p: q, qdot, qddot, the torques of the nominal inverse dynamics there (the
// contact's residual left for the solver) and, at point 0, sigma+.
void storeStartPoint(const RobotModel& model, Stance stance, const CollocationTranscription& tr, int p,
                     const VectorN& q, const VectorN& qdot, const VectorN& qddot, DynamicsTerms& terms,
                     std::vector<double>& x) {
  const int n = tr.dof(), v = tr.qVariable(p);
  for (int j = 0; j < n; ++j) {
    x[v + j] = q[j];
    x[v + n + j] = qdot[j];
    x[v + 2 * n + j] = qddot[j];
  }
  model.nominalTerms(stance, q, qdot, terms);
  const VectorN tau = terms.M * qddot + terms.C + terms.G;
  for (int j = 1; j < n; ++j) x[tr.tauVariable(p) + j - 1] = tau[j];
  if (p == 0) x[tr.sigmaPlusVariable()] = terms.M.row(0).dot(qdot);
}

// A start's numbers shared by every point: T, theta+, theta-, the coefficients.
void storeStartShared(const CollocationTranscription& tr, const PeriodicGaitDesign& design, double period_s,
                      std::vector<double>& x) {
  x[tr.durationVariable()] = period_s;
  x[tr.thetaPlusVariable()] = design.theta_plus_rad;
  x[tr.thetaMinusVariable()] = design.theta_minus_rad;
  for (int r = 0; r < tr.dof() - 1; ++r)
    for (int k = 0; k <= tr.degree(); ++k) x[tr.alphaVariable(r, k)] = design.alpha(r, k);
}

}  // namespace

std::vector<double> sampleGaitOnGrid(const RobotDescription& robot, const CollocationTranscription& tr,
                                     const PeriodicGaitDesign& gait) {
  const std::shared_ptr<const RobotModel> model = RobotModel::make(robot);
  const ZeroDynamicsGait zd(model, gait, 1, "the warm start");
  const int n = tr.dof(), points = tr.points();
  std::vector<double> x(tr.variables(), 0.0);
  const double period = zd.period();
  DynamicsTerms terms(n);
  for (int p = 0; p < points; ++p) {
    const GaitSample s = zd.sample(0, period * p / (points - 1));
    storeStartPoint(*model, robot.reference_stance, tr, p, s.q_d, s.qdot_d, s.qddot_d, terms, x);
  }
  storeStartShared(tr, gait, period, x);
  return x;
}

std::vector<double> traceAtConstantPhaseRate(const RobotDescription& robot, const CollocationTranscription& tr,
                                             const PeriodicGaitDesign& design, double period_s) {
  const std::shared_ptr<const RobotModel> model = RobotModel::make(robot);
  const int n = tr.dof(), points = tr.points();
  const BezierCurve curve(design.alpha);
  const RowN& c = tr.phase();
  const double span = design.theta_minus_rad - design.theta_plus_rad;
  const double thetadot = span / period_s;
  std::vector<double> x(tr.variables(), 0.0);
  DynamicsTerms terms(n);
  VectorN q(n), qdot(n), qddot(n);
  for (int p = 0; p < points; ++p) {
    const double s = double(p) / (points - 1);
    const BezierValue b = curve.evaluate(s);
    q.tail(n - 1) = b.b;
    qdot.tail(n - 1) = b.db * (thetadot / span);
    qddot.tail(n - 1) = b.ddb * (thetadot * thetadot / (span * span));
    // theta = c q fixes the contact angle; its rates follow from thetadot constant.
    q[0] = (design.theta_plus_rad + s * span - c.tail(n - 1).dot(q.tail(n - 1))) / c[0];
    qdot[0] = (thetadot - c.tail(n - 1).dot(qdot.tail(n - 1))) / c[0];
    qddot[0] = -c.tail(n - 1).dot(qddot.tail(n - 1)) / c[0];
    storeStartPoint(*model, robot.reference_stance, tr, p, q, qdot, qddot, terms, x);
  }
  storeStartShared(tr, design, period_s, x);
  return x;
}

namespace {

// One IPOPT solve of `tr` from `x0` (its objective's own variables set from the rest), and the
// record of its result: `request` is what was asked, `tr` may be on a finer mesh.
CollocationResult solveCollocation(const RobotDescription& robot, const GaitDesignRequest& request,
                                   const CollocationTranscription& tr, std::vector<double> x0,
                                   const DesignProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  tr.setObjectiveVariables(x0.data());
  Ipopt::SmartPtr<CollocationNlp> nlp = new CollocationNlp(tr, std::move(x0), progress);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  setOptions(*app, request);
  if (app->Initialize() != Ipopt::Solve_Succeeded) throw GaitDesignError("gait design: IPOPT did not initialise");
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);

  CollocationResult result;
  result.x = nlp->solution();
  const double* x = result.x.data();
  PeriodicGaitDesign& design = result.design;
  design.robot_name = robot.name;
  design.robot_path = robot.source;
  design.phase.assign(tr.phase().data(), tr.phase().data() + tr.dof());
  design.theta_plus_rad = x[tr.thetaPlusVariable()];
  design.theta_minus_rad = x[tr.thetaMinusVariable()];
  design.alpha.resize(tr.dof() - 1, tr.degree() + 1);
  for (int r = 0; r < tr.dof() - 1; ++r)
    for (int k = 0; k <= tr.degree(); ++k) design.alpha(r, k) = x[tr.alphaVariable(r, k)];
  design.request = request;
  SolverRecord& solver = design.solver;
  solver.name = std::string("Ipopt ") + IPOPT_VERSION +
                " (MUMPS, Lagrangian Hessian by differences of exact gradients), Hermite-Simpson collocation";
  solver.status = ipoptStatusName(status);
  solver.evaluations = Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  solver.mesh_intervals = tr.intervals();
  std::string worst;
  solver.max_violation = tr.maxViolation(x, &worst);
  solver.active_constraint = solver.max_violation > 10 * request.constraint_tolerance
                                 ? "violated: " + worst
                                 : tr.activeConstraints(x, 1e-5);
  result.step_period_s = x[tr.durationVariable()];
  result.cost = tr.costPerMetre(x);
  result.cost_of_transport = tr.costOfTransport(x);
  result.peak_torque_Nm.assign(tr.dof(), 0.0);
  for (int p = 0; p < tr.points(); ++p)
    for (int j = 1; j < tr.dof(); ++j)
      result.peak_torque_Nm[j] = std::max(result.peak_torque_Nm[j], std::abs(x[tr.tauVariable(p) + j - 1]));
  std::vector<std::string> excess;
  design.orbit = checkOrbit(robot, design, verificationIntervals(tr.intervals()), &excess);
  // A mesh too coarse for the motion (a fast post-impact transient) lets the collocated step
  // differ from the zero dynamics of its own coefficients: the record says so.
  const double period_mismatch =
      std::abs(result.step_period_s - design.orbit.step_period_s) / design.orbit.step_period_s;
  if (period_mismatch > 1e-6) {
    std::ostringstream os;
    os.precision(3);
    os << "the collocated period (" << result.step_period_s << " s against the orbit's " << design.orbit.step_period_s
       << " s, " << period_mismatch << " relative)";
    excess.push_back(os.str());
  }
  design.orbit.max_between_grid_excess = std::max(design.orbit.max_between_grid_excess, period_mismatch);
  for (const std::string& e : excess)
    design.orbit.between_grid_excess += (design.orbit.between_grid_excess.empty() ? "" : "; ") + e;
  solver.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

// The solve of `request` on `coarse` (its transcription on the request's mesh) and, while the
// result holds its constraints at its points but exceeds one by more than 1 % on the verification
// grid, on a mesh twice as fine, started from the zero dynamics of the coefficients found (up to
// request.max_mesh_refinements times). The record counts the iterations and time of every solve.
CollocationResult solveWithMeshRefinement(const RobotDescription& robot, const GaitDesignRequest& request,
                                          const CollocationTranscription& coarse, std::vector<double> x0,
                                          const DesignProgress& progress) {
  const double direction = coarse.phaseDirection();
  GaitDesignRequest mesh = request;
  CollocationResult result = solveCollocation(robot, request, coarse, std::move(x0), progress);
  int iterations = result.design.solver.evaluations;
  double time_s = result.design.solver.time_s;
  for (int refinement = 0; refinement < request.max_mesh_refinements; ++refinement) {
    const PeriodicGaitDesign& design = result.design;
    if (design.solver.max_violation > 10 * request.constraint_tolerance ||
        design.orbit.max_between_grid_excess <= kMeshRefinementExcess || 2 * mesh.grid_intervals > kMaxMeshIntervals)
      break;
    mesh.grid_intervals *= 2;
    const CollocationTranscription fine(robot, mesh, direction);
    std::vector<double> start;
    try {
      start = sampleGaitOnGrid(robot, fine, design);
    } catch (const std::exception& e) {
      // No periodic orbit of its own to start from (the coarse step was not its zero dynamics'):
      // the coarse result stands, with its excess on record.
      result.design.orbit.between_grid_excess += "; not refined: " + std::string(e.what());
      break;
    }
    result = solveCollocation(robot, request, fine, std::move(start), progress);
    iterations += result.design.solver.evaluations;
    time_s += result.design.solver.time_s;
  }
  result.design.solver.evaluations = iterations;
  result.design.solver.time_s = time_s;
  return result;
}

}  // namespace

CollocationResult optimizeGaitByCollocation(const RobotDescription& robot, const GaitDesignRequest& request,
                                            const PeriodicGaitDesign& warm_start, const DesignProgress& progress) {
  if (warm_start.robot_name != robot.name)
    throw GaitDesignError("gait design: the warm start is a gait of robot '" + warm_start.robot_name + "', not '" +
                          robot.name + "'");
  if (warm_start.alpha.cols() != request.degree + 1)
    throw GaitDesignError("gait design: the warm start has degree " + std::to_string(warm_start.alpha.cols() - 1) +
                          ", the request " + std::to_string(request.degree) + "; collocation keeps the degree");
  const double direction = warm_start.theta_minus_rad >= warm_start.theta_plus_rad ? 1.0 : -1.0;
  const CollocationTranscription tr(robot, request, direction);
  return solveWithMeshRefinement(robot, request, tr, sampleGaitOnGrid(robot, tr, warm_start), progress);
}

CollocationResult optimizeGaitByCollocation(const RobotDescription& robot, const GaitDesignRequest& request,
                                            const DesignProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const std::shared_ptr<const RobotModel> model = RobotModel::make(robot);
  const double hip_height = standingHipHeight(robot, model->chain(robot.reference_stance));
  const double period = request.step_length_m /
                        (request.speed_mps > 0 ? request.speed_mps : 0.3 * std::sqrt(robot.gravity_mps2 * hip_height));
  CollocationResult best;
  double best_violation = std::numeric_limits<double>::infinity();
  int starts = 0;
  for (const double hip_fraction : {0.5, 0.4, 0.6}) {
    ++starts;
    const PeriodicGaitDesign straight = straightStepDesign(robot, request, hip_fraction);
    const double direction = straight.theta_minus_rad >= straight.theta_plus_rad ? 1.0 : -1.0;
    const CollocationTranscription tr(robot, request, direction);
    std::vector<double> x0 = traceAtConstantPhaseRate(robot, tr, straight, period);
    // A torque margin is reached in two steps: straight steps are far from any gait, and with every
    // bound tightened IPOPT wanders (the nine-link robot at a 10 % margin had not converged after
    // several minutes); the solution without the margin is a near start (there: 46 iterations).
    int iterations = 0;
    double time_s = 0.0;
    if (request.torque_limit_margin > 0) {
      GaitDesignRequest no_margin = request;
      no_margin.torque_limit_margin = 0.0;
      const CollocationResult first =
          solveWithMeshRefinement(robot, no_margin, CollocationTranscription(robot, no_margin, direction), x0, progress);
      iterations = first.design.solver.evaluations;
      time_s = first.design.solver.time_s;
      if (first.design.solver.max_violation <= 10 * request.constraint_tolerance) {
        try {
          x0 = sampleGaitOnGrid(robot, tr, first.design);
        } catch (const std::exception&) {
          // no orbit of its own to start from: the straight steps again
        }
      }
    }
    CollocationResult result = solveWithMeshRefinement(robot, request, tr, std::move(x0), progress);
    result.design.solver.evaluations += iterations;
    result.design.solver.time_s += time_s;
    const double violation = result.design.solver.max_violation;
    if (violation < best_violation) {
      best_violation = violation;
      best = std::move(result);
    }
    if (best_violation <= 10 * request.constraint_tolerance) break;
  }
  best.design.solver.starts = starts;
  best.design.solver.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return best;
}

}  // namespace biped::gaits
