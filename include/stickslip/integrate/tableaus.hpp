// The coefficients of the integration methods (steppers.hpp), as published:
//   dopri5_tableau   Dormand-Prince 5(4) (Hairer, Norsett & Wanner I, Table II.5.2) and the dense
//                    output of Hairer's DOPRI5 code;
//   dop853_tableau   Dormand-Prince 8(5,3) (Hairer's dop853.f, 30 digits);
//   rodas4_tableau   RODAS 4(3) (Hairer & Wanner II, sec. IV.7; the RODAS code, method 1);
//   rodas5p_tableau  Rodas5P 5(4) (Steinebach 2023, BIT 63:27).
#pragma once

namespace stickslip::tableaus {

// Dormand-Prince 5(4) coefficients (Hairer, Norsett & Wanner I, Table II.5.2) and the dense output
// of Hairer's DOPRI5 code.
namespace dopri5_tableau {
/// @var c2
/// The node c2: stage 2 is at t0 + c2 h.
/// @var c3
/// The node c3: stage 3 is at t0 + c3 h.
/// @var c4
/// The node c4: stage 4 is at t0 + c4 h.
/// @var c5
/// The node c5: stage 5 is at t0 + c5 h.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
/// @var a21
/// a21: the weight of k1 in stage 2's argument w0 + h sum_j a2j k_j.
constexpr double a21 = 1.0 / 5;
/// @var a31
/// a31: the weight of k1 in stage 3's argument w0 + h sum_j a3j k_j.
/// @var a32
/// a32: the weight of k2 in stage 3's argument w0 + h sum_j a3j k_j.
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
/// @var a41
/// a41: the weight of k1 in stage 4's argument w0 + h sum_j a4j k_j.
/// @var a42
/// a42: the weight of k2 in stage 4's argument w0 + h sum_j a4j k_j.
/// @var a43
/// a43: the weight of k3 in stage 4's argument w0 + h sum_j a4j k_j.
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
/// @var a51
/// a51: the weight of k1 in stage 5's argument w0 + h sum_j a5j k_j.
/// @var a52
/// a52: the weight of k2 in stage 5's argument w0 + h sum_j a5j k_j.
/// @var a53
/// a53: the weight of k3 in stage 5's argument w0 + h sum_j a5j k_j.
/// @var a54
/// a54: the weight of k4 in stage 5's argument w0 + h sum_j a5j k_j.
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                 a54 = -212.0 / 729;
/// @var a61
/// a61: the weight of k1 in stage 6's argument w0 + h sum_j a6j k_j.
/// @var a62
/// a62: the weight of k2 in stage 6's argument w0 + h sum_j a6j k_j.
/// @var a63
/// a63: the weight of k3 in stage 6's argument w0 + h sum_j a6j k_j.
/// @var a64
/// a64: the weight of k4 in stage 6's argument w0 + h sum_j a6j k_j.
/// @var a65
/// a65: the weight of k5 in stage 6's argument w0 + h sum_j a6j k_j.
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
/// @var a71
/// a71 = b1, the 5th-order weight of k1 (w1 is stage 7's argument, FSAL).
/// @var a73
/// a73 = b3, the 5th-order weight of k3 (w1 is stage 7's argument, FSAL).
/// @var a74
/// a74 = b4, the 5th-order weight of k4 (w1 is stage 7's argument, FSAL).
/// @var a75
/// a75 = b5, the 5th-order weight of k5 (w1 is stage 7's argument, FSAL).
/// @var a76
/// a76 = b6, the 5th-order weight of k6 (w1 is stage 7's argument, FSAL).
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784,
                 a76 = 11.0 / 84;
// e = b - bhat (5th minus 4th order weights)
/// @var e1
/// e1 = b1 - bhat1, the weight of k1 in the error estimate.
/// @var e3
/// e3 = b3 - bhat3, the weight of k3 in the error estimate.
/// @var e4
/// e4 = b4 - bhat4, the weight of k4 in the error estimate.
/// @var e5
/// e5 = b5 - bhat5, the weight of k5 in the error estimate.
/// @var e6
/// e6 = b6 - bhat6, the weight of k6 in the error estimate.
/// @var e7
/// e7 = b7 - bhat7, the weight of k7 in the error estimate.
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                 e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
/// @var d1
/// d1: the weight of k1 in the dense output's r4 = h sum_j d_j k_j.
/// @var d3
/// d3: the weight of k3 in the dense output's r4 = h sum_j d_j k_j.
/// @var d4
/// d4: the weight of k4 in the dense output's r4 = h sum_j d_j k_j.
/// @var d5
/// d5: the weight of k5 in the dense output's r4 = h sum_j d_j k_j.
/// @var d6
/// d6: the weight of k6 in the dense output's r4 = h sum_j d_j k_j.
/// @var d7
/// d7: the weight of k7 in the dense output's r4 = h sum_j d_j k_j.
constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                 d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                 d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
}  // namespace dopri5_tableau

// DOP853: Dormand-Prince 8(5,3) (Hairer, Norsett & Wanner I, sec. II.5 and II.10; the coefficients
// of Hairer's dop853.f code, 30 digits, as in the published table). Stages 0..11 give the 8th-order
// solution (b = a[12]), stage 12 is f(w1) (FSAL), stages 13..15 are the three extra stages of the
// 7th-order dense output, whose coefficients d[0..3] are Hairer's d4j..d7j. e5 is the 5th-order
// error estimator (b minus the embedded 5th-order weights); Hairer's 3rd-order estimator e3 is not
// used (see Dop853Stepper).
namespace dop853_tableau {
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
}  // namespace dop853_tableau

// RODAS (Hairer & Wanner II, sec. IV.7; coefficients of the RODAS code, method 1, as also used by
// Boost.Odeint's rosenbrock4), autonomous form: (I/(gamma h) - J) u_i = f(w0 + sum a_ij u_j) +
// sum c_ij u_j / h. Stages 2..5 have the argument w0 + sum a_ij u_j, stage 6 adds u5 to it, the
// solution adds u6, and u6 is the error estimate. Dense output (3rd order): r2 = sum d[0][j] u_j,
// r3 = sum d[1][j] u_j (Hairer's d2j, d3j).
namespace rodas4_tableau {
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
}  // namespace rodas4_tableau

// Rodas5P (Steinebach 2023, "Construction of Rosenbrock-Wanner method Rodas5P and numerical
// benchmarks within the Julia Differential Equations package", BIT 63:27): order 5(4), 8 stages,
// L-stable and stiffly accurate, in Hairer's RODAS form like rodas4_tableau:: (stages 7 and 8 add g6 and g7
// to the stage argument; the last stage g8 is the error estimate); h[0..2] are the coefficients of
// its 4th-order dense output, y(theta) = (1 - theta) y0 + theta (y1 + (1 - theta) (d1 + theta
// (d2 + theta d3))), d_m = sum_j h[m][j] g_j. Coefficients as published (16-17 digits).
namespace rodas5p_tableau {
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
}  // namespace rodas5p_tableau

/// The two Rosenbrock tableaus as types for RosenbrockStepper: RODAS 4(3).
struct Rodas4Tableau {
  /// @var Rodas4Tableau::stages
  /// The number of stages.
  /// @var Rodas4Tableau::explicit_stages
  /// The stages whose argument is w0 + sum a_ij u_j (the later ones add u_(s-1) to the previous).
  static constexpr int stages = rodas4_tableau::stages, explicit_stages = rodas4_tableau::explicit_stages;
  static constexpr double gamma = rodas4_tableau::gamma;  ///< the diagonal: I/(gamma h) - J
  static constexpr const auto& a = rodas4_tableau::a;     ///< the stage arguments' a_ij
  static constexpr const auto& c = rodas4_tableau::c;     ///< the stage equations' c_ij
  static constexpr const auto& dense = rodas4_tableau::d;  ///< the dense output's rows (r2, r3)
};
/// The two Rosenbrock tableaus as types for RosenbrockStepper: Rodas5P 5(4).
struct Rodas5pTableau {
  /// @var Rodas5pTableau::stages
  /// The number of stages.
  /// @var Rodas5pTableau::explicit_stages
  /// The stages whose argument is w0 + sum a_ij u_j (the later ones add u_(s-1) to the previous).
  static constexpr int stages = rodas5p_tableau::stages, explicit_stages = rodas5p_tableau::explicit_stages;
  static constexpr double gamma = rodas5p_tableau::gamma;  ///< the diagonal: I/(gamma h) - J
  static constexpr const auto& a = rodas5p_tableau::a;     ///< the stage arguments' a_ij
  static constexpr const auto& c = rodas5p_tableau::c;     ///< the stage equations' c_ij
  static constexpr const auto& dense = rodas5p_tableau::hd;  ///< the dense output's rows (d1, d2, d3)
};

}  // namespace stickslip::tableaus
