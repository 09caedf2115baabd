#!/usr/bin/env python3
"""Generate urdf/icub.urdf, the cds_reach iCub model, from the published iCub
kinematics (the iKin Denavit-Hartenberg tables of the iCub v2 arm, torso, eye
and finger chains; Pattacini's iKin library documentation, wiki.icub.org
"ICubFowardKinematics").

Run:  python3 urdf/gen_icub_urdf.py > urdf/icub.urdf

Construction (standard DH, link i: T_i = Rz(q_i + offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i)):
the URDF link moved by joint i has the frame F_{i-1} Rz(q_i) (axis = local z);
the constant "tail" Rz(offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i) of link i becomes
the <origin> of joint i+1 (or of a fixed joint to an end frame).  The iKin base
transform H0 is the origin of the first joint.  So joint values are exactly the
iCub encoder angles (radians) and the end frames equal the iKin end-effectors.

Only numpy-free standard library: this script is also the documentation of the
numbers in the URDF.
"""
import math
import sys

D = math.pi / 180.0
PI2 = math.pi / 2.0


# ---------------------------------------------------------------- small maths
def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return [[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]]


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]


def trans(x, y, z):
    return [[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]]


def eye4():
    return trans(0, 0, 0)


def dh_tail(a, d, alpha, offset):
    """Rz(offset) Tz(d) Tx(a) Rx(alpha): the joint-independent part of a DH link."""
    return mat_mul(mat_mul(mat_mul(rot_z(offset), trans(0, 0, d)), trans(a, 0, 0)), rot_x(alpha))


def inv(t):
    r = [[t[j][i] for j in range(3)] for i in range(3)]
    p = [-sum(r[i][k] * t[k][3] for k in range(3)) for i in range(3)]
    return [r[0] + [p[0]], r[1] + [p[1]], r[2] + [p[2]], [0, 0, 0, 1]]


def rpy_of(t):
    """URDF rpy (R = Rz(y) Ry(p) Rx(r)) of the rotation part of t."""
    r20 = max(-1.0, min(1.0, t[2][0]))
    p = math.asin(-r20)
    if abs(math.cos(p)) > 1e-9:
        r = math.atan2(t[2][1], t[2][2])
        y = math.atan2(t[1][0], t[0][0])
    else:  # gimbal lock: put everything in yaw
        r = 0.0
        y = math.atan2(-t[0][1], t[1][1])
    return r, p, y


def clean(v):
    v = 0.0 if abs(v) < 1e-12 else v
    return f"{v:.9g}"


def origin_xml(t):
    r, p, y = rpy_of(t)
    return (f'<origin xyz="{clean(t[0][3])} {clean(t[1][3])} {clean(t[2][3])}" '
            f'rpy="{clean(r)} {clean(p)} {clean(y)}"/>')


def frame_z_to(v):
    """A transform whose z axis points along v (for cylinders between two points)."""
    n = math.sqrt(sum(c * c for c in v))
    z = [c / n for c in v]
    helper = [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0]
    x = [helper[1] * z[2] - helper[2] * z[1], helper[2] * z[0] - helper[0] * z[2],
         helper[0] * z[1] - helper[1] * z[0]]
    nx = math.sqrt(sum(c * c for c in x))
    x = [c / nx for c in x]
    y = [z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]]
    return [[x[0], y[0], z[0], 0], [x[1], y[1], z[1], 0], [x[2], y[2], z[2], 0], [0, 0, 0, 1]]


# ---------------------------------------------------------------- model text
out = []


def emit(s):
    out.append(s)


def shape_xml(kind, dims):
    if kind == "cylinder":
        return f'<cylinder radius="{clean(dims[0])}" length="{clean(dims[1])}"/>'
    if kind == "sphere":
        return f'<sphere radius="{clean(dims[0])}"/>'
    return f'<box size="{clean(dims[0])} {clean(dims[1])} {clean(dims[2])}"/>'


def solid_inertia(kind, dims, m):
    """Principal inertia of a homogeneous solid (cylinder about its z)."""
    if kind == "cylinder":
        r, h = dims
        ixx = m * (3 * r * r + h * h) / 12.0
        return ixx, ixx, m * r * r / 2.0
    if kind == "sphere":
        i = 0.4 * m * dims[0] ** 2
        return i, i, i
    x, y, z = dims
    return m * (y * y + z * z) / 12.0, m * (x * x + z * z) / 12.0, m * (x * x + y * y) / 12.0


def link(name, mass=None, shapes=(), collide=True):
    """shapes: list of (kind, dims, placement transform in the link frame).
    The inertia is that of the first shape (a solid of the given mass)."""
    emit(f'  <link name="{name}">')
    if mass is not None:
        kind, dims, place = shapes[0] if shapes else ("sphere", (0.01,), eye4())
        ixx, iyy, izz = solid_inertia(kind, dims, mass)
        emit('    <inertial>')
        emit(f'      {origin_xml(place)}')
        emit(f'      <mass value="{clean(mass)}"/>')
        emit(f'      <inertia ixx="{ixx:.6e}" ixy="0" ixz="0" iyy="{iyy:.6e}" iyz="0" izz="{izz:.6e}"/>')
        emit('    </inertial>')
    for kind, dims, place in shapes:
        emit(f'    <visual>{origin_xml(place)}<geometry>{shape_xml(kind, dims)}</geometry></visual>')
        if collide:
            emit(f'    <collision>{origin_xml(place)}<geometry>{shape_xml(kind, dims)}</geometry></collision>')
    emit('  </link>')


def joint(name, parent, child, origin, lower=None, upper=None, mimic=None, effort=20.0, velocity=10.0):
    kind = "fixed" if lower is None else "revolute"
    emit(f'  <joint name="{name}" type="{kind}">')
    emit(f'    <parent link="{parent}"/><child link="{child}"/>')
    emit(f'    {origin_xml(origin)}')
    if kind == "revolute":
        emit('    <axis xyz="0 0 1"/>')
        emit(f'    <limit lower="{clean(lower)}" upper="{clean(upper)}" effort="{effort}" velocity="{velocity}"/>')
        if mimic is not None:
            emit(f'    <mimic joint="{mimic[0]}" multiplier="{clean(mimic[1])}" offset="0"/>')
    emit('  </joint>')


def segment(vec, radius, trim0=0.0, trim1=0.0):
    """A cylinder from the link origin to vec (link frame), shortened by trim0 at the start and
    trim1 at the end (so that the shapes of links two joints apart do not overlap), or a
    sphere at the origin if the segment is (nearly) empty."""
    n = math.sqrt(sum(c * c for c in vec))
    if n - trim0 - trim1 < 1e-3:
        return ("sphere", (radius,), eye4())
    u = [c / n for c in vec]
    mid = (trim0 + n - trim1) / 2.0
    place = frame_z_to(vec)
    place[0][3], place[1][3], place[2][3] = u[0] * mid, u[1] * mid, u[2] * mid
    return ("cylinder", (radius, n - trim0 - trim1), place)


def tail_vec(t):
    return [t[0][3], t[1][3], t[2][3]]


def at(t, x, y, z):
    """Placement transform: same axes as t's frame, origin at (x,y,z) in the link frame."""
    return trans(x, y, z)


# ------------------------------------------------------------ published tables
# iKin v2 base transform (root -> first torso DH frame): columns are the DH axes.
H0 = [[0, -1, 0, 0], [0, 0, -1, 0], [1, 0, 0, 0], [0, 0, 0, 1]]

# (joint, a, d, alpha, offset, lower, upper)   limits: iCub v2 joint limits
TORSO = [
    ("torso_pitch", 0.032, 0.0, PI2, 0.0, -20 * D, 70 * D),
    ("torso_roll", 0.0, -0.0055, PI2, -PI2, -30 * D, 30 * D),
]
TORSO_YAW_LIMITS = (-50 * D, 50 * D)
# torso-yaw link tails: one physical joint, three published chains branch here
# Link lengths: the published iKin v2 values (in the comments) refined to the iCub v2.5
# geometry by urdf/fit_dh_lengths.py (linear least squares against the joint axes of the
# official iCubGazeboV2_5 model; twists/offsets unchanged). Max axis/palm mismatch 9 mm -> 1 mm.
TAIL_YAW_RIGHT_ARM = (-0.02336, -0.14282, PI2, -105 * D)   # iKin (-0.0233647, -0.1433)
TAIL_YAW_LEFT_ARM = (0.02334, -0.14282, -PI2, 105 * D)     # iKin (0.0233647, -0.1433)
TAIL_YAW_HEAD = (0.00531, -0.22280, -PI2, -PI2)            # iKin (0.0, -0.2233)

RIGHT_ARM = [
    ("r_shoulder_pitch", 0.0, -0.10699, PI2, -PI2, -95.5 * D, 10 * D),   # d iKin -0.10774
    ("r_shoulder_roll", 0.0, 0.0, -PI2, -PI2, 0.0, 160.8 * D),
    ("r_shoulder_yaw", -0.01498, -0.15910, -PI2, -105 * D, -37 * D, 80 * D),  # iKin (-0.015, -0.15228)
    ("r_elbow", 0.01496, 0.0, PI2, 0.0, 15 * D, 106 * D),                 # iKin a 0.015
    ("r_wrist_prosup", 0.0, -0.14230, PI2, -PI2, -60 * D, 60 * D),        # iKin d -0.1413
    ("r_wrist_pitch", 0.0, -0.00081, PI2, PI2, -80 * D, 25 * D),          # iKin d 0
    ("r_wrist_yaw", 0.05923, 0.02506, 0.0, math.pi, -20 * D, 25 * D),     # iKin (0.0625, 0.02598)
]
LEFT_ARM = [
    ("l_shoulder_pitch", 0.0, 0.10701, -PI2, PI2, -95.5 * D, 10 * D),
    ("l_shoulder_roll", 0.0, 0.0, PI2, -PI2, 0.0, 160.8 * D),
    ("l_shoulder_yaw", 0.01499, 0.15909, -PI2, 75 * D, -37 * D, 80 * D),
    ("l_elbow", -0.01498, 0.0, PI2, 0.0, 15 * D, 106 * D),
    ("l_wrist_prosup", 0.0, 0.14230, PI2, -PI2, -60 * D, 60 * D),
    ("l_wrist_pitch", 0.0, 0.00050, PI2, PI2, -80 * D, 25 * D),
    ("l_wrist_yaw", 0.05923, -0.02506, 0.0, 0.0, -20 * D, 25 * D),
]
NECK = [
    ("neck_pitch", 0.0095, 0.0, PI2, PI2, -40 * D, 22 * D),
    ("neck_roll", 0.0, 0.0, -PI2, -PI2, -20 * D, 20 * D),
    ("neck_yaw", -0.0509, 0.08205, -PI2, PI2, -50 * D, 50 * D),   # eyes: no official counterpart
]
EYES_TILT_LIMITS = (-35 * D, 15 * D)
TAIL_TILT_RIGHT = (0.0, 0.034, -PI2, 0.0)
TAIL_TILT_LEFT = (0.0, -0.034, -PI2, 0.0)
EYE_PAN = (0.0, 0.0, PI2, -PI2)  # tail of the eye-pan link: its end is the camera frame
EYE_PAN_LIMITS = (-50 * D, 50 * D)

# ------------------------------------------------------------- mass budget
MASS = {
    "root_link": 1.5, "torso_1": 0.3, "torso_2": 0.5, "chest": 4.5,
    "neck_1": 0.2, "neck_2": 0.3, "head": 1.4, "eyes_tilt_link": 0.05, "r_eye": 0.02, "l_eye": 0.02,
    "shoulder_1": 0.2, "shoulder_2": 0.4, "upper_arm": 0.9, "elbow_1": 0.3, "forearm": 0.5,
    "wrist_1": 0.05, "wrist_2": 0.05, "hand": 0.2, "phalanx": 0.01,
}


def chain(rows, parent, first_origin, links, masses, shapes):
    """Emit a serial DH chain. shapes[i] = (radius, trim0, trim1, collide) of the skeleton
    segment of link i (from its joint to the next joint). Returns (last link, its tail)."""
    origin = first_origin
    for (jn, a, d, alpha, off, lo, hi), ln, m, (r, t0, t1, col) in zip(rows, links, masses, shapes):
        tail = dh_tail(a, d, alpha, off)
        link(ln, m, [segment(tail_vec(tail), r, t0, t1)], collide=col)
        joint(jn, parent, ln, origin, lo, hi)
        parent, origin = ln, tail
    return parent, origin


def arm(side, rows, yaw_tail):
    s = side
    links = [f"{s}_shoulder_1", f"{s}_shoulder_2", f"{s}_upper_arm", f"{s}_elbow_1",
             f"{s}_forearm", f"{s}_wrist_1", f"{s}_wrist_2"]
    masses = [MASS["shoulder_1"], MASS["shoulder_2"], MASS["upper_arm"], MASS["elbow_1"],
              MASS["forearm"], MASS["wrist_1"], MASS["wrist_2"]]
    # collision: shoulder ball, upper arm and forearm cylinders kept clear of the elbow and
    # wrist (a ball at the elbow instead), palm box; the DH helper links only carry visuals
    shapes = [(0.02, 0.0, 0.0, False), (0.03, 0.0, 0.0, True), (0.025, 0.035, 0.045, True),
              (0.026, 0.0, 0.0, True), (0.022, 0.045, 0.03, True), (0.015, 0.0, 0.0, False),
              (0.012, 0.0, 0.0, False)]
    last, tail = chain(rows, "chest", dh_tail(*yaw_tail), links, masses, shapes)
    # palm frame = iKin arm end-effector; a box palm behind it (toward the wrist)
    hand = f"{s}_hand"
    link(hand, MASS["hand"], [("box", (0.055, 0.044, 0.022), trans(-0.0275, 0.0, -0.011))], collide=True)
    joint(f"{s}_hand_fixed_joint", last, hand, tail)
    return hand


def finger(parent, name_rows, h0):
    """name_rows: list of (joint name or None for a blocked dummy link, a, d, alpha, offset,
    lower, upper, mimic). Emits link per moving joint; the dummy link folds into the next origin."""
    origin = h0
    for jn, a, d, alpha, off, lo, hi, mim in name_rows:
        tail = dh_tail(a, d, alpha, off)
        if jn is None:
            origin = mat_mul(origin, tail)
            continue
        ln = jn + "_link"
        # phalanges collide; the abduction/opposition links sit inside the palm: visual only
        inside_palm = jn.endswith(("abduction", "oppose", "hand_finger"))
        link(ln, MASS["phalanx"], [segment(tail_vec(tail), 0.0055, 0.001, 0.001)],
             collide=not inside_palm)
        joint(jn, parent, ln, origin, lo, hi, mimic=mim, effort=2.0)
        parent, origin = ln, tail
    return parent, origin


def mat3(rows, p):
    return [rows[0] + [p[0]], rows[1] + [p[1]], rows[2] + [p[2]], [0, 0, 0, 1]]


def right_hand_fingers(hand):
    # finger base frames in the palm (iKin end-effector) frame, iCub hand (thumb version b)
    thumb_h0 = mat3([[0.478469, 0.063689, -0.875792], [-0.878095, 0.039246, -0.476873],
                     [0.004, 0.997198, 0.074703]], [-0.024029759, -0.01193433, -0.00168926])
    index_h0 = mat3([[0.898138, 0.439714, 0.0], [-0.43804, 0.89472, 0.087156],
                     [0.038324, -0.078278, 0.996195]], [0.00245549, -0.025320433, -0.010973325])
    middle_h0 = mat3([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]],
                     [0.0178, -0.00830233, -0.0118])
    ring_h0 = mat3([[0.9998, 0.0192, 0.0], [0.0191, -0.9960, 0.0872], [0.0017, -0.0871, -0.9962]],
                   [0.001569230, 0.007158757, -0.011458935])
    little_h0 = mat3([[0.9998, 0.0192, 0.0], [0.0191, -0.9960, 0.0872], [0.0017, -0.0871, -0.9962]],
                     [-0.00042147, 0.0232755, -0.00956329])
    # re-orthonormalise the published 4-digit rotations (URDF needs exact rotations)
    def ortho(t):
        import copy
        t = copy.deepcopy(t)
        x = [t[i][0] for i in range(3)]
        z = [t[i][2] for i in range(3)]
        nx = math.sqrt(sum(c * c for c in x)); x = [c / nx for c in x]
        y = [z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]]
        ny = math.sqrt(sum(c * c for c in y)); y = [c / ny for c in y]
        z = [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]]
        for i in range(3):
            t[i][0], t[i][1], t[i][2] = x[i], y[i], z[i]
        return t
    R90 = 90 * D
    finger(hand, [
        ("r_thumb_oppose", 0.0, 0.0, -PI2, 0.0, 10 * D, R90, None),
        (None, 0.021, 0.0056, 0.0, 0.0, 0, 0, None),
        ("r_thumb_proximal", 0.026, 0.0, 0.0, 0.0, 0.0, R90, None),
        ("r_thumb_distal", 0.022, 0.0, 0.0, 0.0, 0.0, R90, None),
        ("r_thumb_distal_2", 0.0168, 0.0, -PI2, 0.0, 0.0, R90, ("r_thumb_distal", 1.0)),
    ], ortho(thumb_h0))
    finger(hand, [
        ("r_hand_finger", 0.0148, 0.0, PI2, 0.0, 0.0, 20 * D, None),
        ("r_index_proximal", 0.0259, 0.0, 0.0, 0.0, 0.0, R90, None),
        ("r_index_distal", 0.022, 0.0, 0.0, 0.0, 0.0, R90, None),
        ("r_index_distal_2", 0.0168, 0.0, -PI2, 0.0, 0.0, R90, ("r_index_distal", 1.0)),
    ], ortho(index_h0))
    finger(hand, [
        ("r_middle_proximal", 0.0285, 0.0, 0.0, 0.0, 0.0, R90, None),
        ("r_middle_distal", 0.024, 0.0, 0.0, 0.0, 0.0, R90, None),
        ("r_middle_distal_2", 0.0168, 0.0, -PI2, 0.0, 0.0, R90, ("r_middle_distal", 1.0)),
    ], ortho(middle_h0))
    finger(hand, [
        ("r_ring_abduction", 0.0148, 0.0, -PI2, -20 * D, 0.0, 20 * D, ("r_hand_finger", 1.0)),
        ("r_pinky", 0.0259, 0.0, 0.0, 0.0, 0.0, R90, None),
        ("r_ring_distal", 0.022, 0.0, 0.0, 0.0, 0.0, R90, ("r_pinky", 1.0)),
        ("r_ring_distal_2", 0.0168, 0.0, -PI2, 0.0, 0.0, R90, ("r_pinky", 1.0)),
    ], ortho(ring_h0))
    finger(hand, [
        ("r_little_abduction", 0.0148, 0.0, -PI2, -20 * D, 0.0, 20 * D, ("r_hand_finger", 1.0)),
        ("r_little_proximal", 0.0219, 0.0, 0.0, 0.0, 0.0, R90, ("r_pinky", 1.0)),
        ("r_little_distal", 0.019, 0.0, 0.0, 0.0, 0.0, R90, ("r_pinky", 1.0)),
        ("r_little_distal_2", 0.0168, 0.0, -PI2, 0.0, 0.0, R90, ("r_pinky", 1.0)),
    ], ortho(little_h0))


def main():
    emit('<?xml version="1.0"?>')
    emit('<!-- GENERATED by urdf/gen_icub_urdf.py from the published iCub v2 kinematics (iKin DH')
    emit('     tables). Do not edit by hand: edit the generator and re-run it.')
    emit('     Frames: root_link at the waist, x backward, y to the robot right, z up.')
    emit('     Joint values are iCub encoder angles in radians. Camera frames r_eye_camera /')
    emit('     l_eye_camera: z = optical axis (out of the lens), x = image right, y = image down.')
    emit('     Palm frames r_hand / l_hand = iKin arm end-effector (official r_hand_dh_frame). -->')
    emit('<robot name="icub_cds_reach">')
    emit('  <mujoco><compiler discardvisual="false" fusestatic="false"/></mujoco>')
    # root: pelvis block below the torso pitch axis
    link("root_link", MASS["root_link"], [("box", (0.10, 0.16, 0.06), trans(0.0, 0.0, -0.03))])
    # torso
    chain(TORSO, "root_link", H0, ["torso_1", "torso_2"], [MASS["torso_1"], MASS["torso_2"]],
          [(0.03, 0.0, 0.0, False), (0.03, 0.0, 0.0, False)])
    torso2_tail = dh_tail(*TORSO[1][1:5])
    head_tail = dh_tail(*TAIL_YAW_HEAD)
    # chest (torso-yaw link): a box between the shoulders, root-aligned at the zero posture
    chest_q0 = mat_mul(mat_mul(H0, dh_tail(*TORSO[0][1:5])), torso2_tail)
    link("chest", MASS["chest"], [("box", (0.09, 0.14, 0.15), root_aligned(chest_q0, (0.01, 0.0, 0.165)))])
    joint("torso_yaw", "torso_2", "chest", torso2_tail, *TORSO_YAW_LIMITS)
    # head
    last, tail = chain(NECK, "chest", head_tail, ["neck_1", "neck_2", "head"],
                       [MASS["neck_1"], MASS["neck_2"], MASS["head"]],
                       [(0.02, 0.0, 0.0, False)] * 3)
    # eyes: common tilt, two pans
    link("eyes_tilt_link", MASS["eyes_tilt_link"], [("sphere", (0.008,), eye4())], collide=False)
    joint("eyes_tilt", "head", "eyes_tilt_link", tail, *EYES_TILT_LIMITS)
    for side, ttail in (("r", TAIL_TILT_RIGHT), ("l", TAIL_TILT_LEFT)):
        link(f"{side}_eye", MASS[f"{side}_eye"], [("sphere", (0.006,), eye4())], collide=False)
        joint(f"{side}_eye_pan", "eyes_tilt_link", f"{side}_eye", dh_tail(*ttail), *EYE_PAN_LIMITS)
        link(f"{side}_eye_camera")
        joint(f"{side}_eye_camera_fixed_joint", f"{side}_eye", f"{side}_eye_camera", dh_tail(*EYE_PAN))
    # head shell (collision): a box behind and above the eyes, in the head link frame
    emit_head_shell()
    # arms and right hand
    rh = arm("r", RIGHT_ARM, TAIL_YAW_RIGHT_ARM)
    arm("l", LEFT_ARM, TAIL_YAW_LEFT_ARM)
    right_hand_fingers(rh)
    emit('</robot>')
    sys.stdout.write("\n".join(out) + "\n")


def root_aligned(link_q0, centre):
    """Placement in a link frame of a shape centred at `centre` (root frame, zero posture)
    with its axes parallel to the root axes at the zero posture."""
    return mat_mul(inv(link_q0), trans(*centre))


def emit_head_shell():
    """Collision shell of the head: a fixed child of the head link, root-aligned at the zero
    posture, kept behind the eyes so that it does not enclose the cameras (MuJoCo would
    render from inside it)."""
    t = mat_mul(mat_mul(H0, dh_tail(*TORSO[0][1:5])), dh_tail(*TORSO[1][1:5]))
    for tail in [dh_tail(*TAIL_YAW_HEAD)] + [dh_tail(*r[1:5]) for r in NECK[:2]]:
        t = mat_mul(t, tail)
    link("head_shell", 0.05, [("box", (0.09, 0.11, 0.10), root_aligned(t, (0.005, 0.0, 0.35)))])
    joint("head_shell_fixed_joint", "head", "head_shell", eye4())


if __name__ == "__main__":
    main()
