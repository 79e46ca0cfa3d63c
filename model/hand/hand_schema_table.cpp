// The hand file's field table: one Record per mapping of the file, its Fields in the file's
// canonical order, each with its unit, bound (in the key's own unit), default and meaning
// (hand_schema.hpp). Everything that knows the file's keys reads them from here.
#include <algorithm>
#include <cstdio>

#include "model/hand/hand_schema.hpp"
#include "model/hand/spring_rate.hpp"

namespace foldhand::model::inline hand::schema {

namespace {

// ---------------------------------------------------------------------------------------------
// Field builders. A member pointer template argument gives a captureless accessor per member.
template <class T>
struct member_of;
template <class C, class V>
struct member_of<V C::*> {
  using klass = C;
  using value = V;
};
template <auto M>
using klass_of = typename member_of<decltype(M)>::klass;

template <auto M>
auto* at(void* rec) {
  return &(static_cast<klass_of<M>*>(rec)->*M);
}
template <auto M>
std::size_t list_size(const void* rec) {
  return (static_cast<const klass_of<M>*>(rec)->*M).size();
}
template <auto M>
void* list_element(void* rec, std::size_t i) {
  return &(static_cast<klass_of<M>*>(rec)->*M)[i];
}
template <auto M>
void list_resize(void* rec, std::size_t n) {
  (static_cast<klass_of<M>*>(rec)->*M).resize(n);
}

Field base_field(const char* key, Kind kind, const char* doc) {
  Field f;
  f.key = key, f.kind = kind, f.doc = doc;
  return f;
}

template <auto M>
Field num(const char* key, Unit u, Bound b, const char* doc, const char* why = "",
          std::optional<double> def = std::nullopt) {
  Field f = base_field(key, Kind::kNumber, doc);
  f.unit = u, f.bound = b, f.why = why, f.default_value = def;
  f.number = &at<M>;
  return f;
}
template <auto M>
Field integer(const char* key, const char* doc, std::optional<double> def = std::nullopt) {
  Field f = base_field(key, Kind::kInteger, doc);
  f.default_value = def;
  f.integer = &at<M>;
  return f;
}
template <auto M>
Field text(const char* key, const char* doc, const char* def = nullptr) {
  Field f = base_field(key, Kind::kString, doc);
  f.default_text = def;
  f.string = &at<M>;
  return f;
}
template <auto M>
Field vec3(const char* key, Unit u, Bound b, const char* doc, const char* why = "") {
  Field f = base_field(key, Kind::kVector3, doc);
  f.unit = u, f.bound = b, f.why = why;
  f.vector = &at<M>;
  return f;
}
template <auto M>
Field record(const char* key, const Record& r, const char* doc) {
  Field f = base_field(key, Kind::kRecord, doc);
  f.record = &r;
  f.child = [](void* rec) -> void* { return at<M>(rec); };
  return f;
}
template <auto M>
Field list(const char* key, const Record& r, const char* doc, bool optional = false) {
  Field f = base_field(key, Kind::kRecordList, doc);
  f.record = &r;
  if (optional) f.default_value = 0;
  f.size = &list_size<M>;
  f.element = &list_element<M>;
  f.resize = &list_resize<M>;
  return f;
}
template <auto M>
Field strings(const char* key, const char* doc) {
  Field f = base_field(key, Kind::kStringList, doc);
  f.strings = &at<M>;
  return f;
}
Field with_comment(Field f, std::string (*c)(const void*)) {
  f.comment = c;
  return f;
}
Field when(Field f, bool (*present)(const void*)) {
  f.present = present;
  return f;
}

// ---------------------------------------------------------------------------------------------
// The records, leaves first.
const TorsionSpring& spring_of(const void* r) {
  return *static_cast<const TorsionSpring*>(r);
}
bool by_geometry(const void* r) {
  return spring_of(r).geometry.has_value();
}
template <double TorsionSpringGeometry::*M>
double* geometry_at(void* r) {
  return &(*static_cast<TorsionSpring*>(r)->geometry.*M);
}
Field geometry_num(const char* key, double* (*acc)(void*), Unit u, Bound b, const char* doc,
                   const char* why) {
  Field f = base_field(key, Kind::kNumber, doc);
  f.unit = u, f.bound = b, f.why = why, f.number = acc, f.present = &by_geometry;
  return f;
}

// The rate a reader resolves from the geometry as written (file values back in SI).
std::string rate_comment(const void* r) {
  const TorsionSpring& s = spring_of(r);
  if (!s.geometry) return "";
  TorsionSpringGeometry w = *s.geometry;
  w.wire_diameter_m = file_value(w.wire_diameter_m, kMm) * kMm.to_si;
  w.outer_diameter_m = file_value(w.outer_diameter_m, kMm) * kMm.to_si;
  w.total_coils = file_value(w.total_coils, kNone);
  char buf[96];
  std::snprintf(buf, sizeof buf, "by wire geometry: resolves to %.4g N·mm/rad",
                torsion_rate_nm_per_rad(w) * 1e3);
  return buf;
}

Record make_torsion() {
  Record r{"torsion spring", {}};
  Field rate = num<&TorsionSpring::rate_nm_per_rad>(
      "rate_nmm_per_rad", kNmmPerRad, {1e-3, 1e6}, "torsional rate",
      "hair spring … 1 kN·m/rad; also the rate a wire geometry resolves to");
  rate.present = [](const void* p) { return !by_geometry(p); };
  r.fields.push_back(rate);
  r.fields.push_back(with_comment(
      geometry_num("wire_diameter_mm", &geometry_at<&TorsionSpringGeometry::wire_diameter_m>, kMm,
                   {0.05, 20}, "wire diameter d", "finest spring wire … heavy industrial wire"),
      &rate_comment));
  r.fields.push_back(geometry_num("outer_diameter_mm",
                                  &geometry_at<&TorsionSpringGeometry::outer_diameter_m>, kMm,
                                  {0.2, 300}, "coil outer diameter OD", "also > 2·wire"));
  r.fields.push_back(geometry_num("total_coils", &geometry_at<&TorsionSpringGeometry::total_coils>,
                                  kNone, {0.25, 1000}, "coil count N (taken as active)",
                                  "a quarter turn … a long coil"));
  r.fields.push_back(geometry_num("free_leg_angle_deg",
                                  &geometry_at<&TorsionSpringGeometry::free_leg_angle_rad>, kDeg,
                                  {0, 360}, "angle between the legs when unloaded", "one turn"));
  Field material = base_field("material", Kind::kChoice, "wire material");
  material.choices = {"music_wire", "stainless_302"};
  material.default_text = "music_wire";
  material.present = &by_geometry;
  material.choice = [](const void* p) {
    return spring_of(p).geometry->material == WireMaterial::kStainless302 ? 1 : 0;
  };
  material.set_choice = [](void* p, int i) {
    static_cast<TorsionSpring*>(p)->geometry->material =
        i == 1 ? WireMaterial::kStainless302 : WireMaterial::kMusicWire;
  };
  r.fields.push_back(material);
  r.fields.push_back(num<&TorsionSpring::unloaded_angle_rad>(
      "unloaded_angle_deg", kDeg, {-360, 360}, "joint angle at which the torque is zero",
      "one turn either way"));
  return r;
}

Record make_dorsal() {
  using D = DorsalSpring;
  return {"dorsal spring",
          {num<&D::anchor_proximal_m>("anchor_proximal_mm", kMm, {0.1, 500}, "l_{n-1}",
                                      "within a phalanx length"),
           num<&D::anchor_distal_m>("anchor_distal_mm", kMm, {0.1, 500}, "l_n"),
           num<&D::bearing_radius_m>("bearing_radius_mm", kMm, {0.05, 100}, "r1",
                                     "also below both anchors"),
           num<&D::alpha0_rad>("alpha0_deg", kDeg, {0.01, 180}, "α0", "Eq. 3 needs α0 > 0"),
           num<&D::rate_n_per_m>("rate_n_per_mm", kNPerMm, {1e-5, 10000}, "k_n",
                                 "elastic band … stiff die spring"),
           num<&D::free_length_m>("free_length_mm", kMm, {0.1, 1000}, "l_{n,s0}")}};
}

Record make_phalanx(const Record& dorsal) {
  using P = Phalanx;
  return {
      "phalanx",
      {num<&P::length_m>("length_mm", kMm, {1, 500}, "joint to next joint (or tip)",
                         "a millimetre link … half a metre"),
       num<&P::thickness_m>("thickness_mm", kMm, {0.5, 200}, "palmar–dorsal"),
       num<&P::width_m>("width_mm", kMm, {0.5, 200}, "width"),
       num<&P::joint_min_rad>("joint_min_deg", kDeg, {-180, 180}, "flexion lower limit", "", 0.0),
       num<&P::joint_max_rad>("joint_max_deg", kDeg, {-180, 180}, "flexion upper limit"),
       num<&P::contact_at>("contact_at", kNone, {0, 1}, "contact candidate along the length",
                           "a fraction of the length", 0.5),
       num<&P::tendon_moment_arm_m>("tendon_moment_arm_mm", kMm, {0.1, 100},
                                    "flexor tendon moment arm"),
       record<&P::dorsal>("dorsal_spring", dorsal, "the dorsal extension spring")}};
}

Record make_mount() {
  return {"mount",
          {vec3<&Pose::position_m>("position_mm", kMm, {-1000, 1000}, "base frame origin",
                                   "within a metre of the base axis"),
           vec3<&Pose::rpy_rad>("rpy_deg", kDeg, {-360, 360}, "roll, pitch, yaw",
                                "one turn either way")}};
}

Record make_base(const Record& torsion) {
  using B = CompliantBase;
  return {"compliant base",
          {vec3<&B::axis>("axis", kNone, {-1e6, 1e6}, "rotation axis, normalised on reading",
                          "direction, normalised on reading; bounded so its norm cannot overflow"),
           num<&B::min_rad>("min_deg", kDeg, {-180, 180}, "compliant-base range, lower"),
           num<&B::max_rad>("max_deg", kDeg, {-180, 180}, "compliant-base range, upper"),
           record<&B::spring>("spring", torsion, "the base's torsion spring")}};
}

Record make_finger(const Record& mount, const Record& base, const Record& phalanx) {
  using F = Finger;
  return {"finger",
          {text<&F::name>("name", "unique"),
           text<&F::frame>("frame", "metacarpal frame the finger is mounted on"),
           record<&F::mount>("mount", mount, "pose of the finger base frame"),
           record<&F::base>("base", base, "the compliant rotating base"),
           num<&F::tendon_pulley_radius_m>("tendon_pulley_radius_mm", kMm, {0.5, 200},
                                           "finger servo pulley radius", "servo horn pulleys"),
           text<&F::servo>("servo", "the finger's servo"),
           when(text<&F::sensor>("sensor", "fingertip sensor", ""),
                [](const void* p) { return !static_cast<const F*>(p)->sensor.empty(); }),
           list<&F::phalanges>("phalanges", phalanx, "proximal first")}};
}

Record make_frame() {
  using Fr = PalmFrame;
  return {"frame",
          {text<&Fr::name>("name", "unique"),
           integer<&Fr::side>("side", "+1 thumb side, 0 fixed middle, -1 little side"),
           integer<&Fr::layer>("layer", "stacking layer"),
           num<&Fr::abduction_min_rad>("abduction_min_deg", kDeg, {-180, 180}, "compression stop",
                                       "a frame turns less than half a turn", 0.0),
           num<&Fr::abduction_max_rad>("abduction_max_deg", kDeg, {-180, 180}, "abduction stop"),
           num<&Fr::hole_angle_rad>("hole_angle_deg", kDeg, {-180, 180}, "tendon hole angle", "",
                                    0.0)}};
}

Record make_palm_spring(const Record& torsion) {
  using S = PalmSpring;
  return {"spring",
          {text<&S::inner>("inner", "the frame nearer the middle"),
           text<&S::outer>("outer", "the next frame outward"),
           record<&S::spring>("spring", torsion, "its torsion spring")}};
}

Record make_tendon() {
  return {"tendon",
          {text<&PalmTendon::name>("name", "unique"),
           strings<&PalmTendon::route>("route", "frames from the middle outward")}};
}

const Palm& palm_of(const void* p) {
  return *static_cast<const Palm*>(p);
}
// A fixed palm without servo writes only the mechanism numbers it was given (0 = not given).
template <double Palm::*M>
bool dim_given(const void* p) {
  return !fixed_palm_without_servo(palm_of(p)) || palm_of(p).*M != 0;
}

Record make_palm(const Record& frame, const Record& spring, const Record& tendon) {
  Field l1 = when(num<&Palm::hole_radius_l1_m>("hole_radius_l1_mm", kMm, {0.5, 500}, "l1",
                                               "a hole must clear the axis; 0.5 m is a large "
                                               "robot palm"),
                  &dim_given<&Palm::hole_radius_l1_m>);
  l1.comment = [](const void* p) -> std::string {
    return fixed_palm_without_servo(palm_of(p))
               ? "fixed palm: only the middle frame (side 0) and no palm servo"
               : "l1: tendon-hole distance from the base axis; d: plate offset between adjacent "
                 "layers; b: plate thickness";
  };
  return {
      "palm",
      {l1,
       when(num<&Palm::layer_offset_d_m>("layer_offset_d_mm", kMm, {0.1, 100}, "d",
                                         "thinnest printable plate stack … a 10 cm stack per "
                                         "layer"),
            &dim_given<&Palm::layer_offset_d_m>),
       when(num<&Palm::plate_thickness_b_m>("plate_thickness_b_mm", kMm, {0, 100}, "b",
                                            "0 allowed (a path without plate allowance); also < d"),
            &dim_given<&Palm::plate_thickness_b_m>),
       when(num<&Palm::pulley_radius_m>("pulley_radius_mm", kMm, {0.5, 200},
                                        "palm servo pulley radius", "servo horn pulleys"),
            &dim_given<&Palm::pulley_radius_m>),
       when(text<&Palm::servo>("servo", "the palm servo", ""),
            [](const void* p) { return !palm_of(p).servo.empty(); }),
       with_comment(list<&Palm::frames>("frames", frame, "metacarpal frames"),
                    [](const void*) -> std::string {
                      return "side: 1 thumb side, 0 the fixed middle frame, -1 little side; "
                             "hole_angle_deg is measured from +y towards the frame's own side";
                    }),
       list<&Palm::springs>("springs", spring, "torsion springs between frames", true),
       list<&Palm::tendons>("tendons", tendon, "palm tendons", true)}};
}

Record make_servo() {
  using S = Servo;
  return {"servo",
          {text<&S::name>("name", "unique"), text<&S::model>("model", "e.g. HPS-0618SG"),
           integer<&S::channel>("channel", "PWM channel"),
           num<&S::pulse_min_us>("pulse_min_us", kUs, {10, 100000}, "shortest pulse",
                                 "also pulse_min < neutral < max ≤ period"),
           num<&S::pulse_neutral_us>("pulse_neutral_us", kUs, {10, 100000}, "neutral pulse"),
           num<&S::pulse_max_us>("pulse_max_us", kUs, {10, 100000}, "longest pulse"),
           num<&S::period_us>("period_us", kUs, {1000, 100000}, "PWM period", "1 kHz … 10 Hz PWM",
                              20000.0),
           num<&S::travel_rad>("travel_deg", kDeg, {0.1, 360}, "angle swept"),
           integer<&S::direction>("direction", "+1 or -1", 1.0),
           num<&S::stall_torque_nm>("stall_torque_nmm", kNmm, {0.1, 1e6}, "stall torque",
                                    "micro servo … 1 kN·m")}};
}

Record make_front_end() {
  using E = SensorFrontEnd;
  Field vref = num<&E::v_ref_v>("v_ref_v", kV, {0.01, 50, true}, "amplifier drive",
                                "either sign (Tekscan's inverting circuit uses −1 V), not 0");
  return {"front end",
          {vref,
           num<&E::feedback_resistance_ohm>("feedback_resistance_ohm", kOhm, {1, 1e9}, "R_F",
                                            "1 Ω … 1 GΩ"),
           integer<&E::adc_bits>("adc_bits", "ADC resolution"),
           num<&E::adc_reference_v>("adc_reference_v", kV, {0.1, 50}, "ADC full scale")}};
}

Record make_sensor(const Record& front_end) {
  using S = Sensor;
  return {"sensor",
          {text<&S::name>("name", "unique"), text<&S::finger>("finger", "the finger it sits on"),
           text<&S::model>("model", "e.g. FlexiForce A101"),
           num<&S::full_scale_n>("full_scale_n", kN, {0.01, 100000}, "rated range"),
           record<&S::front_end>("front_end", front_end, "the FlexiForce front end")}};
}

Record make_contact() {
  return {"contact",
          {num<&Contact::friction_mu>("friction_mu", kNone, {0.001, 10}, "Coulomb friction",
                                      "PTFE on steel … tacky silicone")}};
}

Record make_control() {
  using C = Control;
  return {
      "control",
      {num<&C::thumb_force_setpoint_n>("thumb_force_setpoint_n", kN, {0, 10000},
                                       "thumb force setpoint", "also ≤ `max_fingertip_force_n`"),
       num<&C::kp_deg_per_n>("kp_deg_per_n", kDegPerN, {0, 10000}, "PD gain"),
       num<&C::kd_deg_s_per_n>("kd_deg_s_per_n", kDegSPerN, {0, 10000}, "derivative gain"),
       num<&C::loop_period_s>("loop_period_ms", kMs, {0.01, 10000}, "control loop period",
                              "100 kHz … 0.1 Hz"),
       num<&C::output_clamp_deg>("output_clamp_deg", kPlainDeg, {0.001, 360},
                                 "largest command change per loop"),
       num<&C::max_fingertip_force_n>("max_fingertip_force_n", kN, {0.01, 10000}, "safety limit"),
       num<&C::max_tendon_tension_n>("max_tendon_tension_n", kN, {0.01, 100000}, "safety limit")}};
}

Record make_envelope() {
  using E = Envelope;
  return {"envelope",
          {num<&E::length_m>("length_mm", kMm, {1, 5000}, "along y"),
           num<&E::width_m>("width_mm", kMm, {1, 5000}, "along x"),
           num<&E::thickness_m>("thickness_mm", kMm, {1, 5000}, "along z")}};
}

struct Records {
  Record torsion = make_torsion();
  Record dorsal = make_dorsal();
  Record phalanx = make_phalanx(dorsal);
  Record mount = make_mount();
  Record base = make_base(torsion);
  Record finger = make_finger(mount, base, phalanx);
  Record frame = make_frame();
  Record palm_spring = make_palm_spring(torsion);
  Record tendon = make_tendon();
  Record palm = make_palm(frame, palm_spring, tendon);
  Record servo = make_servo();
  Record front_end = make_front_end();
  Record sensor = make_sensor(front_end);
  Record contact = make_contact();
  Record control = make_control();
  Record envelope = make_envelope();
  Record hand = make_hand();

  Record make_hand() const {
    Field version = base_field("schema_version", Kind::kVersion, "must be 1");
    version.default_value = 1;
    return {
        "hand",
        {version, text<&Hand::name>("name", "the hand's name"),
         with_comment(record<&Hand::palm>("palm", palm, "the palm"),
                      [](const void* h) -> std::string {
                        return fixed_palm_without_servo(static_cast<const Hand*>(h)->palm)
                                   ? "Fixed palm: one rigid metacarpal frame, nothing folds"
                                   : "Fan-shaped folding palm: metacarpal frames, springs that "
                                     "open them, tendons that close them";
                      }),
         with_comment(list<&Hand::fingers>("fingers", finger, "thumb first"),
                      [](const void*) -> std::string {
                        return "Fingers, thumb first; phalanges proximal first, one flexion joint "
                               "each";
                      }),
         with_comment(list<&Hand::servos>("servos", servo, "at least one"),
                      [](const void*) -> std::string {
                        return "PWM servos: the pulse width maps linearly to travel_deg";
                      }),
         with_comment(list<&Hand::sensors>("sensors", sensor, "fingertip sensors", true),
                      [](const void*) -> std::string {
                        return "Fingertip force sensors; front end V_out = -v_ref * R_F / R_S";
                      }),
         record<&Hand::contact>("contact", contact, "friction"),
         with_comment(record<&Hand::control>("control", control, "thumb force control"),
                      [](const void*) -> std::string {
                        return "Thumb force control and safety limits, as the firmware runs them";
                      }),
         with_comment(record<&Hand::envelope>("envelope", envelope, "outer dimensions"),
                      [](const void*) -> std::string {
                        return "Outer dimensions the design must fit (y, x, z)";
                      })}};
  }
};

const Records& records() {
  static const Records r;
  return r;
}

}  // namespace

const Record& hand_record() {
  return records().hand;
}
const Record& torsion_spring_record() {
  return records().torsion;
}
const Record& palm_record() {
  return records().palm;
}
const Record& base_record() {
  return records().base;
}

}  // namespace foldhand::model::inline hand::schema
