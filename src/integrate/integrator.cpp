#include "stickslip/integrate/integrator.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <utility>
#include <fmt/format.h>

#include "stickslip/linear/jacobian.hpp"

namespace stickslip {

std::string_view method_name(Method m) {
  switch (m) {
    case Method::automatic: return "auto";
    case Method::dopri5: return "dopri5";
    case Method::rodas4: return "rodas4";
    case Method::rodas5p: return "rodas5p";
    case Method::dop853: return "dop853";
  }
  return "?";
}

Method method_from_name(std::string_view name) {
  if (name == "auto" || name == "automatic") return Method::automatic;
  if (name == "explicit" || name == "dopri5") return Method::dopri5;
  if (name == "implicit" || name == "rodas4") return Method::rodas4;
  if (name == "rodas5p") return Method::rodas5p;
  if (name == "dop853") return Method::dop853;
  throw InputError(fmt::format(
      "method '{}' is unknown (allowed: auto, explicit (= dopri5), dop853, implicit (= rodas4), rodas5p)",
      name));
}

std::string_view status_name(IntegrationStatus s) {
  switch (s) {
    case IntegrationStatus::success: return "success";
    case IntegrationStatus::stopped: return "stopped";
    case IntegrationStatus::step_size_underflow: return "step_size_underflow";
    case IntegrationStatus::max_steps: return "max_steps";
    case IntegrationStatus::non_finite: return "non_finite";
  }
  return "?";
}

State<double> DenseStep::at_theta(double th) const {
  const double th1 = 1.0 - th;
  State<double> w;
  for (int i = 0; i < state_dim; ++i)
    w[i] = r[0][i] +
           th * (r[1][i] +
                 th1 * (r[2][i] +
                        th * (r[3][i] +
                              th1 * (r[4][i] + th * (r[5][i] + th1 * (r[6][i] + th * r[7][i]))))));
  return w;
}

State<double> physical_scales(const Parameters& p) {
  return {p[Param::Fs] / p[Param::k], std::max(std::abs(p[Param::vb]), p[Param::vs]),
          p[Param::Fs] / p[Param::sigma0]};
}

namespace {
double spectral_radius_of(const Eigen::Matrix3d& jac) {
  return Eigen::EigenSolver<Eigen::Matrix3d>(jac, false).eigenvalues().cwiseAbs().maxCoeff();
}
}  // namespace

double spectral_radius(const Parameters& p, const State<double>& w) {
  return spectral_radius_of(state_jacobian(p.values(), w));
}

namespace {

template <class G>
double locate(const DenseStep& dense, const G& g, double lo, double hi) {
  double glo = g(dense.at_theta(lo));
  double ghi = g(dense.at_theta(hi));
  if (glo == 0.0) return lo;
  if (ghi == 0.0) return hi;
  if ((glo < 0) == (ghi < 0)) return hi;  // no bracket (caller's sign test saw rounding): end
  std::uintmax_t iters = 60;
  // Terminate when the bracket is below ~4 ulp of t (theta scaled by h/|t|).
  const double scale = std::abs(dense.h) / std::max(std::abs(dense.t0) + std::abs(dense.h), 1e-300);
  auto tol = [scale](double a, double b) {
    return std::abs(b - a) * scale <= 4.0 * std::numeric_limits<double>::epsilon() ||
           std::abs(b - a) <= 4.0 * std::numeric_limits<double>::epsilon();
  };
  auto fn = [&](double th) { return g(dense.at_theta(th)); };
  const auto r = boost::math::tools::toms748_solve(fn, lo, hi, glo, ghi, tol, iters);
  // The end on the side the function is heading to: the event has happened at that time.
  return r.second;
}

// Dormand-Prince 5(4) coefficients (Hairer, Norsett & Wanner I, Table II.5.2) and the dense output
// of Hairer's DOPRI5 code.
namespace dp {
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                 a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784,
                 a76 = 11.0 / 84;
// e = b - bhat (5th minus 4th order weights)
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                 e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                 d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                 d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
}  // namespace dp

// DOP853: Dormand-Prince 8(5,3) (Hairer, Norsett & Wanner I, sec. II.5 and II.10; the coefficients
// of Hairer's dop853.f code, 30 digits, as in the published table). Stages 0..11 give the 8th-order
// solution (b = a[12]), stage 12 is f(w1) (FSAL), stages 13..15 are the three extra stages of the
// 7th-order dense output, whose coefficients d[0..3] are Hairer's d4j..d7j. e5 is the 5th-order
// error estimator (b minus the embedded 5th-order weights); Hairer's 3rd-order estimator e3 is not
// used (see Stepper::dop853).
namespace d8 {
constexpr double c[16] = {0.0, 0.526001519587677318785587544488e-01, 0.789002279381515978178381316732e-01, 0.118350341907227396726757197510, 0.281649658092772603273242802490, 0.333333333333333333333333333333, 0.25, 0.307692307692307692307692307692, 0.651282051282051282051282051282, 0.6, 0.857142857142857142857142857142, 1.0, 1.0, 0.1, 0.2, 0.777777777777777777777777777778};
constexpr double a[16][16] = {
    {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {5.26001519587677318785587544488e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {2.95875854768068491816892993775e-2, 0.0, 8.87627564304205475450678981324e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {2.41365134159266685502369798665e-1, 0.0, -8.84549479328286085344864962717e-1, 9.24834003261792003115737966543e-1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {3.7037037037037037037037037037e-2, 0.0, 0.0, 1.70828608729473871279604482173e-1, 1.25467687566822425016691814123e-1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {3.7109375e-2, 0.0, 0.0, 1.70252211019544039314978060272e-1, 6.02165389804559606850219397283e-2, -1.7578125e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {3.70920001185047927108779319836e-2, 0.0, 0.0, 1.70383925712239993810214054705e-1, 1.07262030446373284651809199168e-1, -1.53194377486244017527936158236e-2, 8.27378916381402288758473766002e-3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {6.24110958716075717114429577812e-1, 0.0, 0.0, -3.36089262944694129406857109825, -8.68219346841726006818189891453e-1, 2.75920996994467083049415600797e1, 2.01540675504778934086186788979e1, -4.34898841810699588477366255144e1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {4.77662536438264365890433908527e-1, 0.0, 0.0, -2.48811461997166764192642586468, -5.90290826836842996371446475743e-1, 2.12300514481811942347288949897e1, 1.52792336328824235832596922938e1, -3.32882109689848629194453265587e1, -2.03312017085086261358222928593e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {-9.3714243008598732571704021658e-1, 0.0, 0.0, 5.18637242884406370830023853209, 1.09143734899672957818500254654, -8.14978701074692612513997267357, -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1, 2.49360555267965238987089396762, -3.0467644718982195003823669022, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {2.27331014751653820792359768449, 0.0, 0.0, -1.05344954667372501984066689879e1, -2.00087205822486249909675718444, -1.79589318631187989172765950534e1, 2.79488845294199600508499808837e1, -2.85899827713502369474065508674, -8.87285693353062954433549289258, 1.23605671757943030647266201528e1, 6.43392746015763530355970484046e-1, 0.0, 0.0, 0.0, 0.0, 0.0},
    {5.42937341165687622380535766363e-2, 0.0, 0.0, 0.0, 0.0, 4.45031289275240888144113950566, 1.89151789931450038304281599044, -5.8012039600105847814672114227, 3.1116436695781989440891606237e-1, -1.52160949662516078556178806805e-1, 2.01365400804030348374776537501e-1, 4.47106157277725905176885569043e-2, 0.0, 0.0, 0.0, 0.0},
    {5.61675022830479523392909219681e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 2.53500210216624811088794765333e-1, -2.46239037470802489917441475441e-1, -1.24191423263816360469010140626e-1, 1.5329179827876569731206322685e-1, 8.20105229563468988491666602057e-3, 7.56789766054569976138603589584e-3, -8.298e-3, 0.0, 0.0, 0.0},
    {3.18346481635021405060768473261e-2, 0.0, 0.0, 0.0, 0.0, 2.83009096723667755288322961402e-2, 5.35419883074385676223797384372e-2, -5.49237485713909884646569340306e-2, 0.0, 0.0, -1.08347328697249322858509316994e-4, 3.82571090835658412954920192323e-4, -3.40465008687404560802977114492e-4, 1.41312443674632500278074618366e-1, 0.0, 0.0},
    {-4.28896301583791923408573538692e-1, 0.0, 0.0, 0.0, 0.0, -4.69762141536116384314449447206, 7.68342119606259904184240953878, 4.06898981839711007970213554331, 3.56727187455281109270669543021e-1, 0.0, 0.0, 0.0, -1.39902416515901462129418009734e-3, 2.9475147891527723389556272149, -9.15095847217987001081870187138, 0.0},
};
constexpr double e5[12] = {0.1312004499419488073250102996e-1, 0.0, 0.0, 0.0, 0.0, -0.1225156446376204440720569753e1, -0.4957589496572501915214079952, 0.1664377182454986536961530415e1, -0.3503288487499736816886487290, 0.3341791187130174790297318841, 0.8192320648511571246570742613e-1, -0.2235530786388629525884427845e-1};
constexpr double d[4][16] = {
    {-0.84289382761090128651353491142e1, 0.0, 0.0, 0.0, 0.0, 0.56671495351937776962531783590, -0.30689499459498916912797304727e1, 0.23846676565120698287728149680e1, 0.21170345824450282767155149946e1, -0.87139158377797299206789907490, 0.22404374302607882758541771650e1, 0.63157877876946881815570249290, -0.88990336451333310820698117400e-1, 0.18148505520854727256656404962e2, -0.91946323924783554000451984436e1, -0.44360363875948939664310572000e1},
    {0.10427508642579134603413151009e2, 0.0, 0.0, 0.0, 0.0, 0.24228349177525818288430175319e3, 0.16520045171727028198505394887e3, -0.37454675472269020279518312152e3, -0.22113666853125306036270938578e2, 0.77334326684722638389603898808e1, -0.30674084731089398182061213626e2, -0.93321305264302278729567221706e1, 0.15697238121770843886131091075e2, -0.31139403219565177677282850411e2, -0.93529243588444783865713862664e1, 0.35816841486394083752465898540e2},
    {0.19985053242002433820987653617e2, 0.0, 0.0, 0.0, 0.0, -0.38703730874935176555105901742e3, -0.18917813819516756882830838328e3, 0.52780815920542364900561016686e3, -0.11573902539959630126141871134e2, 0.68812326946963000169666922661e1, -0.10006050966910838403183860980e1, 0.77771377980534432092869265740, -0.27782057523535084065932004339e1, -0.60196695231264120758267380846e2, 0.84320405506677161018159903784e2, 0.11992291136182789328035130030e2},
    {-0.25693933462703749003312586129e2, 0.0, 0.0, 0.0, 0.0, -0.15418974869023643374053993627e3, -0.23152937917604549567536039109e3, 0.35763911791061412378285349910e3, 0.93405324183624310003907691704e2, -0.37458323136451633156875139351e2, 0.10409964950896230045147246184e3, 0.29840293426660503123344363579e2, -0.43533456590011143754432175058e2, 0.96324553959188282948394950600e2, -0.39177261675615439165231486172e2, -0.14972683625798562581422125276e3},
};
}  // namespace d8

// DOP853 stage argument w0 + h sum_{j < S} a[S][j] k[j], unrolled at compile time. Why: the zero
// coefficients (24 of the 90 in the stages, the weights and the error estimator) are skipped, and
// the newest stage k[S-1] is added last, so that only one multiply and one add wait for the
// evaluation that produced it; the stages are a latency chain, and f is cheap (~30 ns of
// dependent latency).
template <int S, int J>
inline void d8_add(State<double>& acc, const std::array<State<double>, 16>& k) {
  constexpr double c = d8::a[S][J];
  if constexpr (c != 0.0)
    for (int i = 0; i < state_dim; ++i) acc[i] += c * k[J][i];
}
// The sum without the newest stage: w0 + h sum_{j < S-1} a[S][j] k[j] (the fused stage chain of
// Stepper::dop853 adds k[S-1] itself; d8_stage adds it here).
template <int S, int... J>
inline State<double> d8_base(const State<double>& w0, double h,
                             const std::array<State<double>, 16>& k,
                             std::integer_sequence<int, J...>) {
  State<double> acc{0.0, 0.0, 0.0};
  (d8_add<S, J>(acc, k), ...);
  State<double> y;
  for (int i = 0; i < state_dim; ++i) y[i] = w0[i] + h * acc[i];
  return y;
}
template <int S>
inline State<double> d8_stage(const State<double>& w0, double h,
                              const std::array<State<double>, 16>& k) {
  State<double> y = d8_base<S>(w0, h, k, std::make_integer_sequence<int, S - 1>{});
  const double h_last = h * d8::a[S][S - 1];
  for (int i = 0; i < state_dim; ++i) y[i] += h_last * k[S - 1][i];
  return y;
}
// sum_j c[j] k[j][i] over the non-zero c[j] (the error estimator).
template <const double (&C)[12], int... J>
inline double d8_dot(const std::array<State<double>, 16>& k, int i, std::integer_sequence<int, J...>) {
  double acc = 0.0;
  ((C[J] != 0.0 ? acc += C[J] * k[J][i] : acc), ...);
  return acc;
}

// RODAS (Hairer & Wanner II, sec. IV.7; coefficients of the RODAS code, method 1, as also used by
// Boost.Odeint's rosenbrock4), autonomous form: (I/(gamma h) - J) u_i = f(w0 + sum a_ij u_j) +
// sum c_ij u_j / h. Stages 2..5 have the argument w0 + sum a_ij u_j, stage 6 adds u5 to it, the
// solution adds u6, and u6 is the error estimate. Dense output (3rd order): r2 = sum d[0][j] u_j,
// r3 = sum d[1][j] u_j (Hairer's d2j, d3j).
namespace ro {
constexpr int stages = 6, explicit_stages = 5;
constexpr double gamma = 0.25;
constexpr double a[5][4] = {
    {},
    {0.1544000000000000e+01},
    {0.9466785280815826e+00, 0.2557011698983284e+00},
    {0.3314825187068521e+01, 0.2896124015972201e+01, 0.9986419139977817e+00},
    {0.1221224509226641e+01, 0.6019134481288629e+01, 0.1253708332932087e+02, -0.6878860361058950e+00}};
constexpr double c[6][5] = {
    {},
    {-0.5668800000000000e+01},
    {-0.2430093356833875e+01, -0.2063599157091915e+00},
    {-0.1073529058151375e+00, -0.9594562251023355e+01, -0.2047028614809616e+02},
    {0.7496443313967647e+01, -0.1024680431464352e+02, -0.3399990352819905e+02, 0.1170890893206160e+02},
    {0.8083246795921522e+01, -0.7981132988064893e+01, -0.3152159432874371e+02, 0.1631930543123136e+02,
     -0.6058818238834054e+01}};
constexpr double d[2][5] = {
    {0.1012623508344586e+02, -0.7487995877610167e+01, -0.3480091861555747e+02, -0.7992771707568823e+01,
     0.1025137723295662e+01},
    {-0.6762803392801253e+00, 0.6087714651680015e+01, 0.1643084320892478e+02, 0.2476722511418386e+02,
     -0.6594389125716872e+01}};
}  // namespace ro

// Rodas5P (Steinebach 2023, "Construction of Rosenbrock-Wanner method Rodas5P and numerical
// benchmarks within the Julia Differential Equations package", BIT 63:27): order 5(4), 8 stages,
// L-stable and stiffly accurate, in Hairer's RODAS form like ro:: (stages 7 and 8 add g6 and g7
// to the stage argument; the last stage g8 is the error estimate); h[0..2] are the coefficients of
// its 4th-order dense output, y(theta) = (1 - theta) y0 + theta (y1 + (1 - theta) (d1 + theta
// (d2 + theta d3))), d_m = sum_j h[m][j] g_j. Coefficients as published (16-17 digits).
namespace r5 {
constexpr int stages = 8, explicit_stages = 6;
constexpr double gamma = 0.21193756319429014;
constexpr double a[7][6] = {
    {},
    {3.0},
    {2.849394379747939, 0.45842242204463923},
    {-6.954028509809101, 2.489845061869568, -10.358996098473584},
    {2.8029986275628964, 0.5072464736228206, -0.3988312541770524, -0.04721187230404641},
    {-7.502846399306121, 2.561846144803919, -11.627539656261098, -0.18268767659942256,
     0.030198172008377946},
    {}};
constexpr double c[8][7] = {
    {},
    {-14.155112264123755},
    {-17.97296035885952, -2.859693295451294},
    {147.12150275711716, -1.41221402718213, 71.68940251302358},
    {165.43517024871676, -0.4592823456491126, 42.90938336958603, -5.961986721573306},
    {24.854864614690072, -3.0009227002832186, 47.4931110020768, 5.5814197821558125,
     -0.6610691825249471},
    {30.91273214028599, -3.1208243349937974, 77.79954646070892, 34.28646028294783,
     -19.097331116725623, -28.087943162872662},
    {37.80277123390563, -3.2571969029072276, 112.26918849496327, 66.9347231244047,
     -40.06618937091002, -54.66780262877968, -9.48861652309627}};
constexpr double hd[3][8] = {
    {25.948786856663858, -2.5579724845846235, 10.433815404888879, -2.3679251022685204,
     0.524948541321073, 1.1241088310450404, 0.4272876194431874, -0.17202221070155493},
    {-9.91568850695171, -0.9689944594115154, 3.0438037242978453, -24.495224566215796,
     20.176138334709044, 15.98066361424651, -6.789040303419874, -6.710236069923372},
    {11.419903575922262, 2.8879645146136994, 72.92137995996029, 80.12511834622643,
     -52.072871366152654, -59.78993625266729, -0.15582684282751913, 4.883087185713722}};
}  // namespace r5

// The two tableaus as types for Stepper::rosenbrock.
struct RodasTableau {
  static constexpr int stages = ro::stages, explicit_stages = ro::explicit_stages;
  static constexpr double gamma = ro::gamma;
  static constexpr const auto& a = ro::a;
  static constexpr const auto& c = ro::c;
};
struct Rodas5pTableau {
  static constexpr int stages = r5::stages, explicit_stages = r5::explicit_stages;
  static constexpr double gamma = r5::gamma;
  static constexpr const auto& a = r5::a;
  static constexpr const auto& c = r5::c;
};

using W = State<double>;

inline bool finite(const W& w) {
  return std::isfinite(w[0]) && std::isfinite(w[1]) && std::isfinite(w[2]);
}

struct Trial {
  W w0{};
  W w1{};
  std::array<W, 16> k{};       // dop853 stages (kept for the lazy dense output)
  bool dense_pending = false;  // dop853: dense coefficients not yet computed
  W f1{};             // f(w1) (dopri5: FSAL)
  double f1_smooth_y = 0.0, f1_late = 0.0;  // dop853, fused: f1[1] = f1_smooth_y - f1_late
  double err = 0.0;   // error norm
  double err_sq = 0.0;  // dop853: err^2
  double stiff = 0.0; // dopri5: h * lambda estimate (Hairer)
  DenseStep dense;
};

// The belt oscillator as a system for the stepper: f, its AD Jacobian, the switching function v_r.
struct BeltSystem {
  ParamArray<double> pv;
  W rhs(const W& w) const { return belt_rhs(pv, w); }
  Eigen::Matrix3d jacobian(const W& w) const { return state_jacobian(pv, w); }
  double switching(const W& w) const { return get(pv, Param::vb) - w[1]; }
  // The stage form for dop853's fused chain (belt_rhs_stage_form): f = smooth - late e_y, with the
  // Stribeck function at u, and u = (v_b - y) / v_s affine in y (scaled_relative_velocity_at),
  // so that u at y = base - c late is scaled_vr(base) + c du_dlate late.
  BeltStageForm<double> rhs_stage_form(const W& w, double u) const {
    return belt_rhs_stage_form(pv, w, u);
  }
  double scaled_vr(double y) const { return scaled_relative_velocity_at(pv, y); }
  double du_dlate = 1.0 / get(pv, Param::vs);  // -du/dy
};

struct LinearWrap {
  const LinearSystem& sys;
  W rhs(const W& w) const {
    const Eigen::Vector3d f = sys.a * Eigen::Vector3d(w[0], w[1], w[2]);
    return {f[0], f[1], f[2]};
  }
  Eigen::Matrix3d jacobian(const W&) const { return sys.a; }
  double switching(const W& w) const { return sys.switching_value - w[1]; }
};

template <class Sys>
class Stepper {
 public:
  Stepper(const Sys& sys, const W& scales, const IntegrateOptions& o, IntegrationStats& stats)
      : sys_(sys), rtol_(o.rtol), stats_(stats) {
    for (int i = 0; i < state_dim; ++i) atol_[i] = o.atol[i] < 0 ? o.rtol * scales[i] : o.atol[i];
  }

  W rhs(const W& w) {
    ++stats_.f_evals;
    return sys_.rhs(w);
  }

  double norm(const W& e, const W& w0, const W& w1) const {
    double s = 0;
    for (int i = 0; i < state_dim; ++i) {
      const double sk = atol_[i] + rtol_ * std::max(std::abs(w0[i]), std::abs(w1[i]));
      const double q = e[i] / sk;
      s += q * q;
    }
    return std::sqrt(s / state_dim);
  }

  // Hairer's starting step (Solving ODEs I, sec. II.4), order q.
  double initial_step(const W& w0, const W& f0, double q, double hmax) {
    double d0 = 0, d1 = 0;
    for (int i = 0; i < state_dim; ++i) {
      const double sk = atol_[i] + rtol_ * std::abs(w0[i]);
      d0 += (w0[i] / sk) * (w0[i] / sk);
      d1 += (f0[i] / sk) * (f0[i] / sk);
    }
    d0 = std::sqrt(d0 / state_dim);
    d1 = std::sqrt(d1 / state_dim);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = std::min(h0, hmax);
    W w1;
    for (int i = 0; i < state_dim; ++i) w1[i] = w0[i] + h0 * f0[i];
    const W f1 = rhs(w1);
    double d2 = 0;
    for (int i = 0; i < state_dim; ++i) {
      const double sk = atol_[i] + rtol_ * std::abs(w0[i]);
      d2 += ((f1[i] - f0[i]) / sk) * ((f1[i] - f0[i]) / sk);
    }
    d2 = std::sqrt(d2 / state_dim) / h0;
    const double dm = std::max(d1, d2);
    const double h1 = dm <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dm, 1.0 / (q + 1));
    return std::min({100 * h0, h1, hmax});
  }

  [[gnu::flatten]] void dopri5(const W& w0, const W& k1, double t0, double h, Trial& tr) {
    using namespace dp;
    W y, k2, k3, k4, k5, k6, k7, y6;
    for (int i = 0; i < 3; ++i) y[i] = w0[i] + h * a21 * k1[i];
    k2 = rhs(y);
    for (int i = 0; i < 3; ++i) y[i] = w0[i] + h * (a31 * k1[i] + a32 * k2[i]);
    k3 = rhs(y);
    for (int i = 0; i < 3; ++i) y[i] = w0[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    k4 = rhs(y);
    for (int i = 0; i < 3; ++i)
      y[i] = w0[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    k5 = rhs(y);
    for (int i = 0; i < 3; ++i)
      y6[i] = w0[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    k6 = rhs(y6);
    W& w1 = tr.w1;
    for (int i = 0; i < 3; ++i)
      w1[i] = w0[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
    k7 = rhs(w1);
    tr.f1 = k7;
    W e;
    for (int i = 0; i < 3; ++i)
      e[i] = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
    tr.err = norm(e, w0, w1);
    // Hairer's stiffness test: h * |k7 - k6| / |w1 - y6| estimates h * |lambda|.
    double num = 0, den = 0;
    for (int i = 0; i < 3; ++i) {
      num += (k7[i] - k6[i]) * (k7[i] - k6[i]);
      den += (w1[i] - y6[i]) * (w1[i] - y6[i]);
    }
    tr.stiff = den > 0 ? h * std::sqrt(num / den) : 0.0;
    DenseStep& d = tr.dense;
    d.t0 = t0;
    d.h = h;
    for (int i = 0; i < 3; ++i) {
      const double ydiff = w1[i] - w0[i];
      const double bspl = h * k1[i] - ydiff;
      d.r[0][i] = w0[i];
      d.r[1][i] = ydiff;
      d.r[2][i] = bspl;
      d.r[3][i] = ydiff - h * k7[i] - bspl;
      d.r[4][i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
      d.r[5][i] = d.r[6][i] = d.r[7][i] = 0.0;
    }
    tr.dense_pending = false;
  }

  // Systems that offer the stage form of f (BeltSystem) get the fused stage chain.
  static constexpr bool fused_stages = requires(const Sys& s, const W& w) {
    s.rhs_stage_form(w, 0.0);
    s.scaled_vr(0.0);
  };

  // DOP853 step (12 new f evaluations; the dense output costs 3 more and is only computed when
  // asked for: events, observers, uniform output). flatten: f is inlined into the stage chain
  // (no spills of the stage values around a call; bench/README.md). k1 = f(w0), given as
  // k1_smooth_y - k1_late in its y component when the previous step computed it in stage form
  // (otherwise k1_smooth_y = k1[1], k1_late = 0). fuse: the fused chain, if Sys offers it.
  [[gnu::flatten]] void dop853(const W& w0, const W& k1, double k1_smooth_y, double k1_late,
                               double t0, double h, Trial& tr, bool fuse) {
    using namespace d8;
    auto& k = tr.k;
    k[0] = k1;
    W y{};
    W& w1 = tr.w1;
    if constexpr (fused_stages) {
      if (fuse) {
        // Fused stage chain. Stage s has the argument y = base + c k[s-1] with c = h a[s][s-1],
        // and k[s-1][1] = smooth_y - late (belt_rhs_stage_form). Here y[1] = (base[1] + c smooth_y)
        // - c late and the Stribeck argument u = (v_b - y[1]) / v_s is formed as
        // scaled_vr(base[1] + c smooth_y) + (c / v_s) late: the same numbers to rounding, but only
        // a multiply and an add stand between the division that ends `late` and the next exp
        // (in belt_rhs order: a subtraction, a multiply, an add, a subtraction and a multiply).
        // The stages are one latency chain, so this is ~10% of a step (bench/README.md, "Fused
        // stage chain"); the generic path below is the same method (test
        // IntegrateFused.AgreesWithTheGenericStageChainAtFixedSteps).
        std::array<double, 13> sm{}, lt{};
        sm[0] = k1_smooth_y;
        lt[0] = k1_late;
        auto argument = [&]<int S>(std::integral_constant<int, S>, W& arg) {
          const W base = d8_base<S>(w0, h, k, std::make_integer_sequence<int, S - 1>{});
          const double c = h * a[S][S - 1];
          arg[0] = base[0] + c * k[S - 1][0];
          arg[2] = base[2] + c * k[S - 1][2];
          const double b1 = base[1] + c * sm[S - 1];
          arg[1] = b1 - c * lt[S - 1];
          return sys_.scaled_vr(b1) + (c * sys_.du_dlate) * lt[S - 1];
        };
        auto eval = [&](int s, const W& arg, double u) {
          ++stats_.f_evals;
          const BeltStageForm<double> f = sys_.rhs_stage_form(arg, u);
          sm[s] = f.smooth[1];
          lt[s] = f.late;
          k[s] = f.value();
        };
        [&]<int... S>(std::integer_sequence<int, S...>) {
          ((eval(S + 1, y, argument(std::integral_constant<int, S + 1>{}, y))), ...);
        }(std::make_integer_sequence<int, 11>{});
        const double u1 = argument(std::integral_constant<int, 12>{}, w1);
        dop853_finish(w0, y, t0, h, tr, [&] {
          eval(12, w1, u1);
          tr.f1_smooth_y = sm[12];
          tr.f1_late = lt[12];
        });
        return;
      }
    }
    [&]<int... S>(std::integer_sequence<int, S...>) {
      ((y = d8_stage<S + 1>(w0, h, k), k[S + 1] = rhs(y)), ...);
    }(std::make_integer_sequence<int, 11>{});
    w1 = d8_stage<12>(w0, h, k);
    dop853_finish(w0, y, t0, h, tr, [&] {
      k[12] = rhs(w1);
      tr.f1_smooth_y = k[12][1];
      tr.f1_late = 0.0;
    });
  }

  // The rest of a DOP853 step once w1 is known: y is the argument of stage 11, eval_f1 sets
  // k[12] = f(w1).
  template <class EvalF1>
  [[gnu::always_inline]] void dop853_finish(const W& w0, const W& y, double t0, double h, Trial& tr,
                                            EvalF1&& eval_f1) {
    using namespace d8;
    auto& k = tr.k;
    const W& w1 = tr.w1;
    // Error: the embedded 5th-order estimate alone, not Hairer's blend err5^2 / sqrt(err5^2 +
    // 0.01 err3^2) (Solving ODEs I, Eq. II.10.9). Why: on the stick-slip cycle the blend, which is
    // never larger than err5, under-estimates the error: the error in x(100) on S3 stalls at ~2e-9
    // for rtol <= 1e-9, while err5 alone keeps falling with rtol and needs fewer f evaluations
    // for the same error (bench/README.md, "DOP853 error estimate"). It does not need f(w1), so
    // it is computed before that evaluation and overlaps it.
    // The weights 1 / (atol + rtol max(|w0|, |y|)) take the size of the state at t + h from y,
    // the argument of stage 11 (c = 1), instead of Hairer's w1: the two agree to the local
    // error, and y is known one f evaluation earlier, so the division leaves the chain from the
    // last stage to the next step (the controller's latency is on the critical path: see the
    // dop853 controller in integrate_impl).
    double err5 = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double s5 = d8_dot<e5>(k, i, std::make_integer_sequence<int, 12>{});
      const double inv_sk = 1.0 / (atol_[i] + rtol_ * std::max(std::abs(w0[i]), std::abs(y[i])));
      err5 += (s5 * inv_sk) * (s5 * inv_sk);
    }
    tr.err_sq = h * h * (err5 * (1.0 / state_dim));
    tr.err = std::sqrt(tr.err_sq);
    eval_f1();
    tr.f1 = k[12];
    double num = 0, den = 0;
    for (int i = 0; i < 3; ++i) {
      num += (k[12][i] - k[11][i]) * (k[12][i] - k[11][i]);
      den += (w1[i] - y[i]) * (w1[i] - y[i]);
    }
    tr.stiff = den > 0 ? h * std::sqrt(num / den) : 0.0;
    tr.w0 = w0;
    tr.dense.t0 = t0;
    tr.dense.h = h;
    tr.dense_pending = true;
  }

  // The 7th-order dense output of DOP853 (Hairer's dop853.f, CONTD8 form).
  void dop853_dense(Trial& tr) {
    using namespace d8;
    auto& k = tr.k;
    const W& w0 = tr.w0;
    const double h = tr.dense.h;
    W y{};
    for (int s = 13; s < 16; ++s) {
      for (int i = 0; i < 3; ++i) {
        double acc = 0.0;
        for (int j = 0; j < s; ++j) acc += a[s][j] * k[j][i];
        y[i] = w0[i] + h * acc;
      }
      k[s] = rhs(y);
    }
    DenseStep& dn = tr.dense;
    for (int i = 0; i < 3; ++i) {
      const double ydiff = tr.w1[i] - w0[i];
      const double bspl = h * k[0][i] - ydiff;
      dn.r[0][i] = w0[i];
      dn.r[1][i] = ydiff;
      dn.r[2][i] = bspl;
      dn.r[3][i] = ydiff - h * k[12][i] - bspl;
      for (int m = 0; m < 4; ++m) {
        double acc = 0.0;
        for (int j = 0; j < 16; ++j) acc += d[m][j] * k[j][i];
        dn.r[4 + m][i] = h * acc;
      }
    }
    tr.dense_pending = false;
  }

  const DenseStep& dense(Trial& tr) {
    if (tr.dense_pending) dop853_dense(tr);
    return tr.dense;
  }

  // Jacobian at the step's start, kept while the start does not change (retries after rejections
  // and landings reuse it).
  const Eigen::Matrix3d& jacobian(const W& w0) {
    if (!jac_valid_ || w0 != jac_at_) {
      jac_ = sys_.jacobian(w0);
      ++stats_.jacobian_evals;
      jac_at_ = w0;
      jac_valid_ = true;
    }
    return jac_;
  }

  // One step of a Rosenbrock method in Hairer's RODAS form (namespaces ro, r5): one Jacobian (kept
  // while the step's start does not change) and one 3x3 LU of I/(gamma h) - J, then per stage
  // u_s = LU^-1 (f(y_s) + sum_{j<s} c_sj u_j / h), with y_s = w0 + sum_{j<s} a_sj u_j for the first
  // stages and y_s = y_(s-1) + u_(s-1) after them; w1 = y + u_last, the error estimate is u_last.
  // Returns false when the result is not finite (a singular system included).
  template <class RT>
  bool rosenbrock(const W& w0, const W& f0, double t0, double h, Trial& tr, std::array<W, RT::stages>& u) {
    const Eigen::Matrix3d& jac = jacobian(w0);
    Eigen::Matrix3d m = -jac;
    m.diagonal().array() += 1.0 / (RT::gamma * h);
    const Eigen::PartialPivLU<Eigen::Matrix3d> lu(m);
    ++stats_.lu_decompositions;
    const double ih = 1.0 / h;
    auto solve_into = [&](int s, const W& fs) {
      Eigen::Vector3d r;
      for (int i = 0; i < 3; ++i) {
        double acc = 0.0;
        for (int j = 0; j < s; ++j) acc += RT::c[s][j] * u[j][i];
        r[i] = s == 0 ? fs[i] : fs[i] + acc * ih;
      }
      const Eigen::Vector3d x = lu.solve(r);
      u[s] = {x[0], x[1], x[2]};
    };
    solve_into(0, f0);
    W y{};
    for (int s = 1; s < RT::stages; ++s) {
      for (int i = 0; i < 3; ++i) {
        if (s < RT::explicit_stages) {
          double acc = w0[i];
          for (int j = 0; j < s; ++j) acc += RT::a[s][j] * u[j][i];
          y[i] = acc;
        } else {
          y[i] += u[s - 1][i];
        }
      }
      solve_into(s, rhs(y));
    }
    const W& e = u[RT::stages - 1];
    for (int i = 0; i < 3; ++i) tr.w1[i] = y[i] + e[i];
    if (!finite(tr.w1) || !finite(e)) return false;
    tr.err = norm(e, w0, tr.w1);
    tr.f1 = rhs(tr.w1);
    tr.dense.t0 = t0;
    tr.dense.h = h;
    tr.dense_pending = false;
    return true;
  }

  // The dense-output sums of a Rosenbrock step, component i: sum_j D[m][j] u_j[i] for each row m.
  template <std::size_t M, std::size_t J, std::size_t S>
  static std::array<double, M> dense_sums(const double (&D)[M][J], const std::array<W, S>& u, int i) {
    std::array<double, M> dd{};
    for (std::size_t m = 0; m < M; ++m)
      for (std::size_t j = 0; j < J; ++j) dd[m] += D[m][j] * u[j][i];
    return dd;
  }

  // RODAS 4(3); dense output of 3rd order: r2, r3 from Hairer's d2j, d3j.
  bool rodas4(const W& w0, const W& f0, double t0, double h, Trial& tr) {
    std::array<W, ro::stages> u{};
    if (!rosenbrock<RodasTableau>(w0, f0, t0, h, tr, u)) return false;
    DenseStep& d = tr.dense;
    for (int i = 0; i < 3; ++i) {
      const std::array<double, 2> dd = dense_sums(ro::d, u, i);
      d.r[0][i] = w0[i];
      d.r[1][i] = tr.w1[i] - w0[i];
      d.r[2][i] = dd[0];
      d.r[3][i] = dd[1];
      d.r[4][i] = d.r[5][i] = d.r[6][i] = d.r[7][i] = 0.0;
    }
    return true;
  }

  // Rodas5P 5(4); its 4th-order dense output (1 - th) y0 + th (y1 + (1 - th) (d1 + th d2 + th^2
  // d3)) in DenseStep's form: th^2 = th - th (1 - th), so r2 = d1, r3 = d2 + d3, r4 = -d3.
  bool rodas5p(const W& w0, const W& f0, double t0, double h, Trial& tr) {
    std::array<W, r5::stages> u{};
    if (!rosenbrock<Rodas5pTableau>(w0, f0, t0, h, tr, u)) return false;
    DenseStep& d = tr.dense;
    for (int i = 0; i < 3; ++i) {
      const std::array<double, 3> dd = dense_sums(r5::hd, u, i);
      d.r[0][i] = w0[i];
      d.r[1][i] = tr.w1[i] - w0[i];
      d.r[2][i] = dd[0];
      d.r[3][i] = dd[1] + dd[2];
      d.r[4][i] = -dd[2];
      d.r[5][i] = d.r[6][i] = d.r[7][i] = 0.0;
    }
    return true;
  }

  const Eigen::Matrix3d& last_jacobian() const { return jac_; }
  double atol(int i) const { return atol_[i]; }

 private:
  Sys sys_;
  double rtol_;
  W atol_{};
  IntegrationStats& stats_;
  Eigen::Matrix3d jac_;
  W jac_at_{};
  bool jac_valid_ = false;
};

int sign_of(double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

bool is_implicit(Method m) { return m == Method::rodas4 || m == Method::rodas5p; }

// 1 / (order of the embedded solution + 1): how the error estimate scales with h (dop853, with its
// own controller, is not asked).
double error_exponent(Method m) { return m == Method::rodas4 ? 0.25 : 0.2; }

// x^(1/8) by three square roots: exact to rounding, and a third of the cost of std::pow, which
// showed up at 5% of a DOP853 run (the controller calls it on every step).
inline double root8(double x) { return std::sqrt(std::sqrt(std::sqrt(x))); }

void validate_options(const State<double>& w0, double t0, double t_end, const IntegrateOptions& o) {
  for (int i = 0; i < state_dim; ++i)
    if (!std::isfinite(w0[i]))
      throw InputError(fmt::format("initial state {}0 = {} is not finite", "xyz"[i], w0[i]));
  if (!std::isfinite(t0)) throw InputError(fmt::format("t0 = {} is not finite", t0));
  if (!std::isfinite(t_end) || !(t_end > t0))
    throw InputError(fmt::format("t_end = {} is out of range (allowed: finite, t_end > t0 = {})",
                                 t_end, t0));
  if (!(o.rtol >= 1e-14 && o.rtol <= 1e-2))
    throw InputError(fmt::format("rtol = {} is out of range (allowed: 1e-14 <= rtol <= 1e-2)", o.rtol));
  for (int i = 0; i < state_dim; ++i)
    if (!std::isfinite(o.atol[i]))
      throw InputError(fmt::format("atol[{}] = {} is not finite (negative: default)", i, o.atol[i]));
  if (!(o.h_max > 0))
    throw InputError(fmt::format("h_max = {} is out of range (allowed: h_max > 0)", o.h_max));
  if (!(o.h_initial >= 0) || !std::isfinite(o.h_initial))
    throw InputError(fmt::format("h_initial = {} is out of range (allowed: >= 0, 0 = automatic)", o.h_initial));
  if (o.fixed_step && !(o.h_initial > 0))
    throw InputError("fixed_step needs h_initial > 0 (the step size)");
  if (o.max_steps < 1)
    throw InputError(fmt::format("max_steps = {} is out of range (allowed: >= 1)", o.max_steps));
  for (std::size_t s = 0; s < o.sections.size(); ++s) {
    const Section& sec = o.sections[s];
    if (sec.component < 0 || sec.component >= state_dim)
      throw InputError(fmt::format("section {} component = {} is out of range (allowed: 0 (x), 1 (y), 2 (z))",
                                   s, sec.component));
    if (!std::isfinite(sec.value))
      throw InputError(fmt::format("section {} value = {} is not finite", s, sec.value));
    if (sec.direction < -1 || sec.direction > 1)
      throw InputError(fmt::format("section {} direction = {} is out of range (allowed: -1, 0, +1)",
                                   s, sec.direction));
  }
  if (o.output == OutputMode::uniform) {
    if (!(o.output_step > 0) || !std::isfinite(o.output_step))
      throw InputError(fmt::format("output step = {} is out of range (allowed: > 0)", o.output_step));
    const double rows = std::floor((t_end - t0) / o.output_step) + 1;
    if (rows > static_cast<double>(o.max_samples))
      throw InputError(fmt::format(
          "output step = {} gives {} rows on [{}, {}], more than the limit max_samples = {}",
          o.output_step, rows, t0, t_end, o.max_samples));
  }
}

}  // namespace

double locate_on_step(const DenseStep& dense, const std::function<double(const State<double>&)>& g,
                      double lo, double hi) {
  return locate(dense, g, lo, hi);
}

namespace {

template <class Sys>
IntegrationResult integrate_impl(const Sys& sys, const W& scales, const State<double>& w0,
                                 double t0, double t_end, const IntegrateOptions& o,
                                 const StepObserver& observer) {
  validate_options(w0, t0, t_end, o);
  IntegrationResult res;
  IntegrationStats& st = res.stats;
  Stepper<Sys> stepper(sys, scales, o, st);
  auto vr_of = [&sys](const W& w) { return sys.switching(w); };

  // Automatic: the explicit method is DOP853 at every tolerance: with its 5th-order error estimate
  // it needs fewer f evaluations than dopri5 for the same error on S3 from rtol 1e-3 to 1e-10, and
  // its per-step overhead is lower (bench/README.md, "DOP853 error estimate").
  const Method explicit_method = Method::dop853;
  // The implicit method: Rodas5P at tight tolerances, where its order 5 pays (auto on S3stiff at
  // rtol 1e-8 / 1e-10: 15.6 / 51.4 ms against 18.4 / 74.6 with rodas4, S1stiff 0.39 / 1.30
  // against 0.49 / 1.62 ms), rodas4 above (at rtol 1e-6 it is the faster and the more accurate
  // one; bench/README.md).
  const Method implicit_method = o.rtol <= 1e-8 ? Method::rodas5p : Method::rodas4;
  Method method = o.method == Method::automatic ? explicit_method : o.method;
  const bool automatic = o.method == Method::automatic;
  auto order_of = [](Method m) {
    return m == Method::dop853 ? 7.0 : (m == Method::dopri5 || m == Method::rodas5p ? 4.0 : 3.0);
  };
  double t = t0;
  W w = w0;
  W f = stepper.rhs(w);
  // f's y component as smooth - late when dop853 computed it in stage form (Stepper::dop853).
  double f_smooth_y = f[1], f_late = 0.0;
  double h = o.h_initial > 0 ? o.h_initial
                             : stepper.initial_step(w, f, order_of(method),
                                                    std::min(o.h_max, t_end - t0));
  h = std::min({h, o.h_max, t_end - t0});

  // Event bookkeeping: the last non-zero sign of each event function (0: not yet known, so a
  // function that starts at zero does not fire at t0).
  const std::size_t nsec = o.sections.size();
  int vr_sign = sign_of(vr_of(w));
  std::vector<int> sec_sign(nsec);
  for (std::size_t s = 0; s < nsec; ++s)
    sec_sign[s] = sign_of(w[o.sections[s].component] - o.sections[s].value);

  // Output
  std::size_t next_sample = 0;
  auto emit_uniform = [&](const DenseStep* d, double upto, bool include_end) {
    while (true) {
      const double ts = t0 + static_cast<double>(next_sample) * o.output_step;
      if (ts > t_end * (1 + 1e-15) + 1e-300) break;
      if (ts > upto || (!include_end && ts == upto)) break;
      res.samples.push_back({ts, d ? (*d)(ts) : w});
      ++next_sample;
    }
  };
  if (o.output == OutputMode::every_step) res.samples.push_back({t, w});
  if (o.output == OutputMode::uniform) emit_uniform(nullptr, t0, true);

  // Controller state (PI controller of Hairer's DOPRI5 / Gustafsson).
  double err_old = 1e-4;
  double h_acc = 0.0, err_acc = 1e-2;  // rodas4 predictive controller
  bool last_rejected = false;
  int stiff_count = 0, nonstiff_count = 0;   // dopri5 stiffness test
  int implicit_checks = 0, easy_count = 0;   // rodas4 -> explicit test
  constexpr int stiff_needed_first = 15;      // consecutive stiff explicit steps before a switch
  int stiff_needed = stiff_needed_first;
  constexpr int implicit_trial_steps = 8;     // implicit steps before the trial verdict
  constexpr double implicit_gain = 4.0;       // how much longer rodas4's steps must have become
  double h_explicit = 0.0;                    // the explicit step at the last switch
  int landing_tries = 0;   // landings of the current step
  int landing_chain = 0;   // consecutive accepted steps that were landings
  double h_before_landing = 0.0;
  const double uround = std::numeric_limits<double>::epsilon();
  std::vector<Event> step_events;
  Trial tr;

  res.status = IntegrationStatus::success;
  while (true) {
    const double remaining = t_end - t;
    if (remaining <= 10 * uround * std::max(std::abs(t_end), 1.0)) break;
    if (st.steps >= o.max_steps) {
      res.status = IntegrationStatus::max_steps;
      res.message = fmt::format("{} steps taken without reaching t_end = {} (reached t = {})",
                                st.steps, t_end, t);
      break;
    }
    if (h >= remaining * (1 - 1e-12) || t + h >= t_end) h = remaining;
    const double h_min = 16 * uround * std::max(std::abs(t), 1.0);
    if (h < h_min) {
      res.status = IntegrationStatus::step_size_underflow;
      res.message = fmt::format("step size {} fell below {} at t = {}", h, h_min, t);
      break;
    }

    bool ok;
    if (method == Method::dopri5) {
      stepper.dopri5(w, f, t, h, tr);
      ok = finite(tr.w1) && std::isfinite(tr.err);
    } else if (method == Method::dop853) {
      stepper.dop853(w, f, f_smooth_y, f_late, t, h, tr, o.fused_stages);
      ok = finite(tr.w1) && std::isfinite(tr.err);
    } else {
      ok = (method == Method::rodas5p ? stepper.rodas5p(w, f, t, h, tr) : stepper.rodas4(w, f, t, h, tr)) &&
           std::isfinite(tr.err);
    }
    if (!ok) {
      ++st.rejected;
      h *= 0.25;
      last_rejected = true;
      if (h < h_min) {
        res.status = IntegrationStatus::non_finite;
        res.message = fmt::format("the state became non-finite at t = {}", t);
        break;
      }
      continue;
    }

    // Land on v_r = 0: if this trial changes the sign of v_r, shorten it to end on the surface.
    if (o.locate_switching && vr_sign != 0) {
      const int s1 = sign_of(vr_of(tr.w1));
      if (s1 != vr_sign) {
        const double th = locate(stepper.dense(tr), vr_of, 0.0, 1.0);
        // Take the step across instead when the state is already within the tolerance of the
        // surface, when the crossing is within a sliver of the start (relative to the step the
        // controller wanted before the first landing), or after two landings in a row (each
        // landing on an interpolant that spans the kink can end a little short): the kink costs
        // nothing measurable there, and this rules out Zeno-like chains of ever shorter steps.
        const double h_ref = landing_chain > 0 ? h_before_landing : h;
        const bool near = std::abs(vr_of(w)) <= stepper.atol(1);
        if (!near && th * h > 1e-6 * h_ref && th < 1.0 - 1e-12 && landing_chain < 2 &&
            landing_tries < 3) {
          if (landing_tries == 0 && landing_chain == 0) h_before_landing = h;
          ++landing_tries;
          ++st.landings;
          h = th * h;
          continue;
        }
      }
    }

    if (tr.err > 1.0 && !o.fixed_step) {
      // Rejected: shrink (no growth right after a rejection).
      ++st.rejected;
      if (method == Method::dop853)  // Hairer's dop853: shrink by at most 1/3
        h *= std::max(1.0 / 3.0, 0.9 / root8(tr.err));
      else
        h *= std::max(0.2, 0.9 * std::pow(tr.err, -error_exponent(method)));
      last_rejected = true;
      continue;
    }

    // Accepted step [t, t + h].
    ++st.steps;
    (is_implicit(method) ? st.steps_implicit : st.steps_explicit)++;
    const W& w1 = tr.w1;
    step_events.clear();
    if (o.locate_switching) {
      const int s1 = sign_of(vr_of(w1));
      if (s1 != 0 && vr_sign != 0 && s1 != vr_sign) {
        const double th = locate(stepper.dense(tr), vr_of, 0.0, 1.0);
        step_events.push_back({EventKind::switching, 0, sign_of(vr_of(w1)) > 0 ? 1 : -1,
                               t + th * h, stepper.dense(tr).at_theta(th)});
      }
      if (s1 != 0) vr_sign = s1;
    }
    for (std::size_t s = 0; s < nsec; ++s) {
      const Section& sec = o.sections[s];
      auto g = [&sec](const W& x) { return x[sec.component] - sec.value; };
      const int s1 = sign_of(g(w1));
      if (s1 != 0 && sec_sign[s] != 0 && s1 != sec_sign[s]) {
        const int dir = s1 > 0 ? 1 : -1;
        if (sec.direction == 0 || sec.direction == dir) {
          const double th = locate(stepper.dense(tr), g, 0.0, 1.0);
          step_events.push_back(
              {EventKind::section, static_cast<int>(s), dir, t + th * h, stepper.dense(tr).at_theta(th)});
        }
      }
      if (s1 != 0) sec_sign[s] = s1;
    }
    std::sort(step_events.begin(), step_events.end(),
              [](const Event& a, const Event& b) { return a.t < b.t; });
    st.events += static_cast<std::int64_t>(step_events.size());
    for (const Event& e : step_events)
      if (e.kind == EventKind::section || o.record_switching) res.events.push_back(e);

    if (o.output == OutputMode::uniform) emit_uniform(&stepper.dense(tr), t + h, true);
    const double t_new = (h == remaining) ? t_end : t + h;
    if (o.output == OutputMode::every_step) {
      if (res.samples.size() < o.max_samples)
        res.samples.push_back({t_new, w1});
      else
        res.samples_truncated = true;
    }
    bool keep_going = true;
    if (observer) keep_going = observer(StepView{stepper.dense(tr), w, w1, step_events, method});

    const double h_taken = h;
    t = t_new;
    w = w1;
    f = tr.f1;
    f_smooth_y = method == Method::dop853 ? tr.f1_smooth_y : f[1];
    f_late = method == Method::dop853 ? tr.f1_late : 0.0;
    res.last_step = h_taken;

    // Next step size: PI controller (dopri5: beta = 0.04, Hairer's DOPRI5), plain for rodas4.
    double hnew;
    if (method == Method::dopri5) {
      const double beta = 0.04, expo1 = 0.2 - beta * 0.75;
      const double e = std::max(tr.err, 1e-10);
      double fac = std::pow(e, expo1) / std::pow(err_old, beta) / 0.9;
      fac = std::clamp(fac, 0.1, 5.0);  // growth <= 10, shrink <= 5
      hnew = h_taken / fac;
    } else if (method == Method::dop853) {
      // Hairer's dop853 controller with beta = 0 (expo1 = 1/8), growth <= 6, shrink <= 3, but the
      // safety factor 0.8 instead of Hairer's 0.9 after an accepted step (a rejected step is cut
      // with 0.9, as in Hairer's code). Why, measured on S3 (bench/README.md, "DOP853 error
      // estimate"): the late-slip steps there sit at the stability boundary (|lambda| up to ~850),
      // where the error grows much faster than h^6 and a controller that aims closer to err = 1
      // keeps overshooting: on a grid of 31 tolerances from 1e-5 to 1e-8, 0.8 gave the
      // smaller error in x(100) at 27 of them and no more f evaluations at 21; at rtol 1e-6 it
      // rejects 590 steps instead of 835. The exponent 1/6 that the 5th-order estimate (err ~
      // h^6) would suggest rejects 2.5x as often as 1/8.
      // The factor 0.8 err^(-1/8) = 0.8 (err^2)^(-1/16) in single precision: the next step's
      // stages wait for it, and after f became cheaper (belt_rhs) its chain of roots and
      // divisions in double outlasted f(w1) and stood on the critical path of every step.
      // Four float square roots and one float division, from err^2 without its square root,
      // took S3 at rtol 1e-6 from 2.24 to ~2.0 ms; the factor is a heuristic, and 7 digits
      // change nothing but the last bits of h (bench/README.md, "Latency of f and of the
      // controller").
      const float e = static_cast<float>(std::max(tr.err_sq, 1e-20));
      const float r = 0.8f / std::sqrt(std::sqrt(std::sqrt(std::sqrt(e))));
      hnew = h_taken * static_cast<double>(std::clamp(r, 1.0f / 3.0f, 6.0f));
    } else {
      // Hairer & Wanner's RODAS controller with Gustafsson's predictive correction (Solving
      // ODEs II, sec. IV.8, Eq. 8.21): damps the step-size oscillation that makes a plain
      // controller reject every few steps.
      // Exponent 1 / (order of the embedded solution + 1): 1/4 for rodas4, 1/5 for rodas5p.
      const double expo = error_exponent(method);
      const double e = std::max(tr.err, 1e-10);
      double fac = std::clamp(std::pow(e, expo) / 0.9, 1.0 / 6.0, 5.0);
      if (h_acc > 0) {
        const double facgus =
            std::clamp((h_acc / h_taken) * std::pow(e * e / err_acc, expo) / 0.9, 1.0 / 6.0, 5.0);
        fac = std::max(fac, facgus);
      }
      h_acc = h_taken;
      err_acc = std::max(1e-2, e);
      hnew = h_taken / fac;
    }
    err_old = std::max(tr.err, 1e-4);
    if (last_rejected) hnew = std::min(hnew, h_taken);
    last_rejected = false;
    if (landing_tries > 0) {
      // The step was cut to reach the surface: the controller's proposal after a short step is
      // too timid; resume with the step the controller had before the cut (bounded growth).
      hnew = std::max(hnew, std::min(h_before_landing, 10 * h_taken));
      landing_tries = 0;
      ++landing_chain;
    } else {
      landing_chain = 0;
    }
    for (const Event& e : step_events)
      if (e.kind == EventKind::switching) landing_chain = 0;
    h = o.fixed_step ? o.h_initial : std::min(hnew, o.h_max);

    // Automatic method choice: to rodas4 when the explicit steps keep hitting the stability
    // boundary, back when rodas4's steps are no longer much longer than the explicit ones.
    if (automatic && !o.fixed_step) {
      if (!is_implicit(method)) {
        // Hairer's stiffness thresholds: 3.25 (dopri5), 6.1 (dop853).
        if (tr.stiff > (method == Method::dop853 ? 6.1 : 3.25)) {
          nonstiff_count = 0;
          if (++stiff_count >= stiff_needed) {
            method = implicit_method;
            ++st.method_switches;
            h_acc = 0.0;
            stiff_count = 0;
            implicit_checks = 0;
            easy_count = 0;
            h_explicit = h_taken;
          }
        } else if (++nonstiff_count >= 6) {
          stiff_count = 0;
        }
      } else if (++implicit_checks == implicit_trial_steps) {
        // Trial: the switch pays only if the implicit steps have grown well beyond the explicit
        // step at the switch; otherwise go back and ask for twice as long a stiff stretch before
        // the next try (up to 100x the first). Why: on S3 the stiff stretches are the late slip
        // phases (|lambda| ~ 500-800, about 0.3 s each), where rodas4's steps reach only 3-5x the
        // explicit ones, and rodas4 (order 4, 3rd-order estimate) is the less accurate method for
        // the same rtol and is kept into the stick phase, where it is also the slower one. With
        // the trial, S3 stays explicit after two failed tries (t ~ 20 s at rtol 1e-6); with the
        // old rule it switched in every cycle and ended 10x less accurate than dop853 alone
        // (bench/README.md). S1 (the decay to the equilibrium) passes at once.
        if (h_taken < implicit_gain * h_explicit) {
          method = explicit_method;
          ++st.method_switches;
          h = std::min(h, h_explicit);
          stiff_needed = std::min(2 * stiff_needed, 100 * stiff_needed_first);
          stiff_count = 0;
          nonstiff_count = 0;
        }
      } else if (implicit_checks % 10 == 0) {
        const double rho = spectral_radius_of(stepper.last_jacobian());
        if (h * rho < 1.5) {
          if (++easy_count >= 3) {
            method = explicit_method;
            ++st.method_switches;
            easy_count = 0;
            stiff_count = 0;
            nonstiff_count = 0;
          }
        } else {
          easy_count = 0;
        }
      }
    }
    if (!keep_going) {
      res.status = IntegrationStatus::stopped;
      break;
    }
  }
  if (o.output == OutputMode::every_step && res.samples.back().t != t && res.samples.size() < o.max_samples)
    res.samples.push_back({t, w});
  res.t = t;
  res.w = w;
  res.last_method = method;
  return res;
}

}  // namespace

IntegrationResult integrate(const Parameters& p, const State<double>& w0, double t0, double t_end,
                            const IntegrateOptions& o, const StepObserver& observer) {
  return integrate_impl(BeltSystem{p.values()}, physical_scales(p), w0, t0, t_end, o, observer);
}

IntegrationResult integrate(const LinearSystem& sys, const State<double>& w0, double t0,
                            double t_end, const IntegrateOptions& o, const StepObserver& observer) {
  return integrate_impl(LinearWrap{sys}, sys.scales, w0, t0, t_end, o, observer);
}

}  // namespace stickslip
