#pragma once
// Small fixed-size geometry in double precision. Hand-written rather than Eigen so that the hot
// headers compile fast and stay plain aggregates that can live in structure-of-arrays buffers.
#include <cmath>
#include <numbers>

namespace qs {

inline constexpr double kPi = std::numbers::pi;

struct Vec3 {
    double x = 0, y = 0, z = 0;
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
inline Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline Vec3 operator*(Vec3 a, double s) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }

// Row-major 3x3 rotation.
struct Mat3 {
    double m[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
};

inline Vec3 operator*(const Mat3& r, Vec3 v) {
    return {r.m[0] * v.x + r.m[1] * v.y + r.m[2] * v.z, r.m[3] * v.x + r.m[4] * v.y + r.m[5] * v.z,
            r.m[6] * v.x + r.m[7] * v.y + r.m[8] * v.z};
}
inline Mat3 operator*(const Mat3& a, const Mat3& b) {
    Mat3 c;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            c.m[3 * i + j] = a.m[3 * i] * b.m[j] + a.m[3 * i + 1] * b.m[3 + j] + a.m[3 * i + 2] * b.m[6 + j];
    return c;
}
inline Mat3 transpose(const Mat3& a) {
    return {{a.m[0], a.m[3], a.m[6], a.m[1], a.m[4], a.m[7], a.m[2], a.m[5], a.m[8]}};
}
inline Vec3 column(const Mat3& r, int j) { return {r.m[j], r.m[3 + j], r.m[6 + j]}; }

// Rotation by angle about a unit axis (Rodrigues).
inline Mat3 axis_angle(Vec3 axis, double angle) {
    const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
    const double x = axis.x, y = axis.y, z = axis.z;
    return {{t * x * x + c, t * x * y - s * z, t * x * z + s * y, t * x * y + s * z, t * y * y + c,
             t * y * z - s * x, t * x * z - s * y, t * y * z + s * x, t * z * z + c}};
}
inline Mat3 rot_z(double angle) { return axis_angle({0, 0, 1}, angle); }

// Roll about x, then pitch about y, then yaw about z, in fixed axes: R = Rz(yaw) Ry(pitch) Rx(roll).
inline Mat3 rpy(double roll, double pitch, double yaw) {
    return axis_angle({0, 0, 1}, yaw) * axis_angle({0, 1, 0}, pitch) * axis_angle({1, 0, 0}, roll);
}

// Unit quaternion stored as (x, y, z, w).
struct Quat {
    double x = 0, y = 0, z = 0, w = 1;
};

inline Mat3 to_matrix(Quat q) {
    const double xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
    const double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
    const double wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
    return {{1 - 2 * (yy + zz), 2 * (xy - wz), 2 * (xz + wy), 2 * (xy + wz), 1 - 2 * (xx + zz),
             2 * (yz - wx), 2 * (xz - wy), 2 * (yz + wx), 1 - 2 * (xx + yy)}};
}

inline Quat quat_from_rpy(double roll, double pitch, double yaw) {
    const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
    const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
    const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
    return {sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy};
}

// Rigid transform mapping child coordinates to parent coordinates: p_parent = rot * p + pos.
struct Pose {
    Mat3 rot;
    Vec3 pos;
};

inline Vec3 operator*(const Pose& t, Vec3 p) { return t.rot * p + t.pos; }
inline Pose operator*(const Pose& a, const Pose& b) { return {a.rot * b.rot, a.rot * b.pos + a.pos}; }
inline Pose inverse(const Pose& t) {
    const Mat3 rt = transpose(t.rot);
    return {rt, -(rt * t.pos)};
}

}  // namespace qs
