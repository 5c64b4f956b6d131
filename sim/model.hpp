#pragma once
// The validated, immutable model: what a system file and a case file describe, with
// every derived quantity (body-fixed points in SMCS, unit vectors) computed once.
// simulate() reads it; it holds no state (docs/DESIGN: Drake's System/Context split).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sim/bodies/rigid_body.hpp"
#include "sim/carriers/carrier.hpp"
#include "sim/components/assembly.hpp"
#include "sim/core/atmosphere.hpp"
#include "sim/core/frames.hpp"
#include "sim/core/ode.hpp"
#include "sim/core/table.hpp"
#include "sim/forces/parachute.hpp"
#include "sim/params.hpp"

namespace icarus {

// Static aerodynamics of a rigid body: C_X C_Y C_Z C_l C_m C_n against alpha [deg],
// beta [deg] and Mach in one table; reference area and length; the aerodynamic
// reference point (from the body C.G., body axes).
struct BodyAero {
  Table coefficients;
  double area_ft2 = 0.0;
  double length_ft = 0.0;
  Vec3 r_ref = Vec3::Zero();
  Vec3 rate_damping = Vec3::Zero();  // C_lp, C_mq, C_nr magnitudes (>= 0; docs P-3), per rad on b / 2V
};

// A slider block fixed in the aircraft (CCS). Blocks 1-3 ride the right rail (1 the
// lowest), 4-6 the left rail (TR-3098 sec. III.C.4).
struct SliderBlock {
  Vec3 r_CSB_ft;   // r_CSBi
  int rail;        // 0 right, 1 left
};

// Man alone (sec. III.H): a rigid body from seat/man separation, MACS = SMCS there.
struct ManAlone {
  double weight_lbf = 0.0;
  MassProperties mass;
  Vec3 r_SM = Vec3::Zero();   // seat/man C.G. to man C.G., SMCS
  Vec3 r_MRR = Vec3::Zero(), r_MLR = Vec3::Zero();  // riser attach points, MACS
  // a man_chute start: turned to trail his risers (docs P-9), or upright as before
  bool trail_risers_at_line_stretch = true;
  BodyAero aero;              // C_XM ... C_nM; r_ref = r_MMCG
};

// Recovery parachute (sec. III.G) as a point mass with included/apparent air mass.
struct RecoveryChute {
  double D0_ft = 0.0;          // D_0RC nominal diameter
  double weight_lbf = 0.0, mass_slug = 0.0;  // W_RC, m_RC
  double k_SQ = 16.0;          // k_SQRC collapsed-canopy factor
  double l_SL_ft = 0.0;        // l_SLRC: suspension-line confluence to canopy C.G.
  double l_riser_ft = 0.0;     // l_RISER
  double riser_hysteresis_velocity_ft_s = 1.0;  // v_h of the riser hysteresis (docs P-1)
  // docs P-10: the risers twist when the man yaws under the canopy (false: his yaw about
  // them free, as printed), from a skirt of this radius (default D0 / pi)
  bool line_twist = true;
  double skirt_radius_ft = 0.0;
  // docs P-11: tau by the distance it moves through the air (clock: t_fRC = k_RC / V as printed)
  parachute::FillLaw fill_law = parachute::FillLaw::clock;
  // docs P-13: it overinflates (parameters Cx, t_Cx; false: the printed drag area)
  bool overinflates = false;
  Table coefficients;          // C_TP, C_NP (projected area) vs alpha [deg]
  // Deployment (phases 1-2)
  Vec3 r_SRC_ft = Vec3::Zero(); // seat/man C.G. to the canopy in its container, SMCS
  double l_RECOV_ft = 0.0;     // collapsed canopy length (apex to skirt)
  double l_SG_ft = 0.0;        // spreader gun length
  double l_FL_ft = 0.0;        // firing lanyard length
  double F_OSO_lbf = 0.0;      // strip-out force
  Vec3 r_SR_ft = Vec3::Zero(); // seat/man C.G. to the riser attach midpoint, SMCS (r_SR)
  // docs P-7: a deployment bag, lines first (absent: the printed canopy-first extraction)
  bool bag = false;
  double bag_drag_area_ft2 = 0.0;  // C_D S of the bag with the canopy in it, phases 1-3
  double F_LS_lbf = 0.0;           // line-stowage force holding the bag to the lines, phase 3
  double t_BS_s = 0.0;             // bag strip: line stretch to canopy stretch (the fill's start)
  // docs P-15: the canopy strips out of its bag progressively under tension (absent: the
  // timed strip t_BS): it pays out against this hold force, canopy stretch at l_RECOV
  bool progressive_strip = false;
  double F_CH_lbf = 0.0;
};

// Seat alone (sec. III.I): from seat/man separation, SACS = SMCS there.
struct SeatAlone {
  double weight_lbf = 0.0;
  MassProperties mass;
  Vec3 r_SSA = Vec3::Zero();   // seat/man C.G. to seat-alone C.G., SMCS
  BodyAero aero;               // r_ref = r_SASCG
};

// Drogue container (sec. III.D) and drogue chute (III.E), one point mass.
struct Drogue {
  Vec3 r_SDC = Vec3::Zero();   // container on the seat, SMCS
  Vec3 V_DP = Vec3::Zero();    // projection velocity relative to the seat, SMCS
  double container_mass_slug = 0.0, container_area_ft2 = 0.0;
  Table container_cd;          // C_DC vs Mach
  double l_DCL_ft = 0.0, l_SLDC_ft = 0.0;
  double D0_ft = 0.0, mass_slug = 0.0, k_SQ = 16.0;
  Table coefficients;          // C_TP, C_NP vs alpha [deg]
  // docs P-11: tau by the distance it moves through the air (clock: t_fDC = k_DC / V_AS as printed)
  parachute::FillLaw fill_law = parachute::FillLaw::clock;
  // where its bridle is tied to the seat before anything takes it over (r_SWRDR, SMCS):
  // the WORD's drogue-line attach point (word.drogue_line_attach_ccs_ft), or without a
  // WORD the drogue block's bridle_attach_ccs_ft
  Vec3 r_bridle_attach = Vec3::Zero();
  // docs P-12: a second leg of the bridle, from this point low on the seat back (SMCS)
  // to the drogue, cut when the WORD is released (or, without a WORD, when the recovery
  // container opens); absent: the printed bridle of one leg
  std::optional<Vec3> r_lower_bridle_attach;
  double bridle_hysteresis_velocity_ft_s = 1.0;  // v_h of its legs' hysteresis (eta_SDC; docs P-1)
};

// WORD rocket (sec. III.F), a point mass from ignition.
struct Word {
  Vec3 r_SWRDA = Vec3::Zero(), r_SWRDR = Vec3::Zero(), r_SRCC = Vec3::Zero();  // SMCS
  double mass_slug = 0.0, area_ft2 = 0.0, d_cg_ft = 0.0, l_WRDL_ft = 0.0;
  double lanyard_hysteresis_velocity_ft_s = 1.0;  // v_h of its lanyard's hysteresis (eta_WRD; docs P-1)
  Table cd;                    // C_DWRD vs Mach
  Table thrust_lbf;            // T_WRD vs time since ignition
  // Inertia-WORD thrust axis, SMCS unit vector (docs P-5): absent, the printed F-1
  // direction opposite the sustainer thrust, down the spine
  std::optional<Vec3> inertia_axis_smcs;
};

// The SEU-3/A decision table (sec. II) as data: the row whose speed and altitude
// bands hold the seat's state at SBR ignition sets the WORD release delay and the
// recovery container's opening altitude.
struct SequencerRow {
  std::string name;
  double keas_lo = 0, keas_hi = 0, alt_lo_ft = 0, alt_hi_ft = 0;
  int delay = 0;  // 0 short, 1 intermediate, 2 long (parameters delay_short ...)
  double Y_RCO_ft = 14000.0;
};
struct Sequencer {
  std::vector<SequencerRow> rows;
};

struct SeatSystem {
  std::string name;

  // Seat/man rigid body (sec. III.B). W_S, m_S = W_S/g, [I] with products.
  double weight_lbf = 0.0;
  MassProperties seat_man;

  // Installation (sec. III.A, appendix B). r_AC in APCS; D_CA from (psi_C, theta_C,
  // phi_C); r_CS0 and D_SC0 the seat/man C.G. and attitude in CCS before motion.
  Vec3 r_AC_ft = Vec3::Zero();
  Mat3 D_CA = Mat3::Identity();
  Vec3 r_CS0_ft = Vec3::Zero();
  Mat3 D_SC0 = Mat3::Identity();
  Vec3 r_CA_ft = Vec3::Zero();  // -D_CA r_AC

  // Body-fixed points in SMCS: r_S... = D_SC0 (r_C... - r_CS0) (sec. III.A).
  Vec3 r_SRRE, r_SLRE;          // rail bottom ends
  Vec3 r_SRCMA, r_SLCMA;        // catapult tube thrust points
  Vec3 r_SRSBR, r_SLSBR;        // sustainer rocket nozzles
  Vec3 r_SRCP, r_SLCP;          // DART confluence points
  Vec3 r_SRC;                   // recovery chute (headbox): centre of pressure at first exposure
  Vec3 u_RR, u_LR;              // SBR thrust line unit vectors, eq. (6)
  double y_CRREO = 0.0, y_CLREO = 0.0;  // initial rail end heights in CCS

  // Aircraft-fixed points (CCS).
  std::array<SliderBlock, 6> slider_blocks{};
  Vec3 r_CRDL_ft = Vec3::Zero(), r_CLDL_ft = Vec3::Zero();  // DART line attach points

  // Catapult (sec. III.C.2): thrust vs time since catapult ignition, ended by stroke.
  Table catapult_right_lbf, catapult_left_lbf;
  double catapult_stroke_ft = 0.0;
  // Sustainer rocket (sec. III.C.3): thrust vs time since ignition.
  Table sbr_right_lbf, sbr_left_lbf;
  double sbr_burn_time_s = 0.0;  // end of the longer thrust table

  // Slider blocks (sec. III.C.4). Friction is regularised: fr = -mu N tanh(v/v_eps).
  double friction_velocity_ft_s = 0.05;

  // Aerodynamics (sec. III.C.5; III.H for the man alone).
  BodyAero seat_man_aero;  // S_S, b_S FULL OUT, r_SSCG FULL OUT

  // DART (sec. III.C.6): F_ADART from line stretch (l_DLO) to line break (l_DLI).
  double dart_l_DLO_ft = 0.0, dart_l_DLI_ft = 0.0;

  ManAlone man;
  RecoveryChute recovery_chute;
  SeatAlone seat_alone;
  Drogue drogue;
  // issue 31: the parts the seat is built from, in the order its passes run them (the
  // seat file's `parts:`; docs/configuration.md "A seat's parts"), and whether the two
  // optional ones are among them: without a drogue the WORD extracts the recovery canopy
  // (its Inertia-WORD, sec. III.F); without a WORD the drogue does (docs P-8)
  std::vector<std::string> parts = {"sequencer", "drogue", "word", "recovery_chute", "harness", "man_alone", "seat_alone"};
  bool has_drogue = true;
  // false: no `word:` block, the drogue extracts the recovery canopy (docs P-8)
  bool has_word = true;
  Word word;
  Sequencer sequencer;

  // Sequencer timing (sec. II, appendix B event times), s after handle pull.
  double t_CI_s = 0.0;
  // This seat's handle pull after the start of the run (0 alone; an ejection_seat
  // component's handle_pull_delay_s in a sequenced ejection): every sequencer time above
  // and every fitted time (t_CU, t_RI, t_DP) counts from it.
  double t_handle_pull_s = 0.0;

  ParameterSet nominal;  // nominal values of every fittable parameter
};

// Where a run starts. Real test programmes test subsystems alone.
enum class StartStage {
  handle_pull,  // the escape sequence from t = 0 on its carrier
  man_chute,    // man alone + recovery chute from spreader-gun fire (drop or sled test)
  seat_drogue,  // seat/man in free flight with its drogue chute at line stretch (drogue test)
  line_stretch, // a system of components released at line stretch (drop test: payload under its canopy)
  release,      // a system of components released packed: each canopy deploys by its own sequence
};

struct DropStart {
  double true_airspeed_ft_s = 0.0;
  double altitude_ft = 0.0;
  double flight_path_rad = 0.0;
  double heading_rad = 0.0;
};

struct CaseSettings {
  std::string name;
  StartStage start = StartStage::handle_pull;
  DropStart drop;
  Vec3 wind_efcs_ft_s = Vec3::Zero();   // (w_x, 0, w_z)
  double terrain_elevation_ft = 0.0;
  double end_time_s = 2.0;
  std::string end_event;       // optional: stop end_delay_s after this event
  double end_delay_s = 0.0;
  double output_rate_hz = 1000.0;
  AtmosphereModel atmosphere = AtmosphereModel::us1976;
  StepControl step;
};

struct Model {
  SeatSystem system;  // a seat system file (the SEU-3/A layout)
  // or a system file of components (sim/components/): the assembly simulate() builds
  std::shared_ptr<const AssemblySpec> assembly;
  Carrier carrier;
  CaseSettings settings;
  std::string system_file, case_file;
  ParameterSet nominal() const { return assembly ? assembly->nominal : system.nominal; }
  // Replaces the nominal values (`icarus fit --set`): a system of components gets its
  // own copy of the spec (the component specs stay shared).
  void set_nominal(const ParameterSet& p) {
    if (!assembly) {
      system.nominal = p;
      return;
    }
    auto copy = std::make_shared<AssemblySpec>(*assembly);
    copy->nominal = p;
    assembly = std::move(copy);
  }
};

}  // namespace icarus
