#include "render/atmosphere_reference.h"

#include <algorithm>
#include <cmath>

namespace meridian::render {

namespace sh = meridian::shared;

namespace {

constexpr float kPi = 3.14159265358979323846f;

// Bilinear sample of a w x h table whose texel centres sit at unit coordinates i / (w - 1).
vec3 bilinear(const std::vector<vec3>& t, int w, int h, float x, float y) {
    const float fx = std::clamp(x, 0.0f, 1.0f) * float(w - 1);
    const float fy = std::clamp(y, 0.0f, 1.0f) * float(h - 1);
    const int x0 = std::min(int(fx), w - 2), y0 = std::min(int(fy), h - 2);
    const float ax = fx - float(x0), ay = fy - float(y0);
    auto at = [&](int i, int j) { return t[size_t(j) * size_t(w) + size_t(i)]; };
    return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), ax),
                    glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), ax), ay);
}

// Bruneton's transmittance parameterization as unit coordinates (x_mu, x_r).
vec2 transmittanceUnit(const sh::AtmosphereConstants& a, float r, float mu) {
    const float Rb = a.radii.x, Rt = a.radii.y;
    const float H = std::sqrt(Rt * Rt - Rb * Rb);
    const float rho = std::sqrt(std::max(r * r - Rb * Rb, 0.0f));
    const float d = sh::atmosphereDistanceToSphereOut(r, mu, Rt);
    const float dMin = Rt - r, dMax = rho + H;
    return vec2((d - dMin) / std::max(dMax - dMin, 1e-6f), rho / H);
}

} // namespace

AtmosphereReference::AtmosphereReference(const sh::AtmosphereConstants& a) : a_(a) {
    trans_.resize(size_t(tw_) * size_t(th_));
    for (int j = 0; j < th_; ++j)
        for (int i = 0; i < tw_; ++i) {
            const vec2 rmu = sh::atmosphereTransmittanceRMu(a_, float(i) / float(tw_ - 1),
                                                            float(j) / float(th_ - 1));
            trans_[size_t(j) * size_t(tw_) + size_t(i)] = transmittance(rmu.x, rmu.y, 256);
        }
}

vec3 AtmosphereReference::transmittance(float r, float mu, int steps) const {
    if (sh::atmosphereHitsGround(r, mu, a_.radii.x)) return vec3(0.0f);
    // Double-precision accumulation: thousands of steps of a float sum lose digits.
    const double tMax = sh::atmosphereDistanceToSphereOut(r, mu, a_.radii.y);
    const double dt = tMax / steps;
    glm::dvec3 tau(0.0);
    for (int i = 0; i < steps; ++i) {
        const double t = (i + 0.5) * dt;
        const double rt = std::sqrt(std::max(t * t + 2.0 * r * mu * t + double(r) * r, 0.0));
        tau += glm::dvec3(sh::atmosphereMedium(a_, float(rt - a_.radii.x)).extinction) * dt;
    }
    return vec3(glm::exp(-tau));
}

vec3 AtmosphereReference::sunTransmittance(float r, float mu) const {
    if (sh::atmosphereHitsGround(r, mu, a_.radii.x)) return vec3(0.0f);
    const vec2 u = transmittanceUnit(a_, r, mu);
    return bilinear(trans_, tw_, th_, u.x, u.y);
}

vec3 AtmosphereReference::multiScatterDirect(float h, float muS) const {
    const int N = 24, steps = 64;
    const float Rb = a_.radii.x, r = Rb + h;
    const vec3 sun = sh::atmosphereLocalSun(muS);
    const vec3 origin(0.0f, 0.0f, r);
    glm::dvec3 sumL(0.0), sumF(0.0);
    for (int i = 0; i < N; ++i) {
        const float cosT = 1.0f - 2.0f * (float(i) + 0.5f) / float(N);
        const float sinT = std::sqrt(std::max(1.0f - cosT * cosT, 0.0f));
        const bool ground = sh::atmosphereHitsGround(r, cosT, Rb);
        const float tMax = ground ? sh::atmosphereDistanceToGround(r, cosT, Rb)
                                  : sh::atmosphereDistanceToSphereOut(r, cosT, a_.radii.y);
        for (int j = 0; j < N; ++j) {
            const float phi = 2.0f * kPi * (float(j) + 0.5f) / float(N);
            const vec3 d(sinT * std::cos(phi), sinT * std::sin(phi), cosT);
            vec3 T(1.0f), L(0.0f), F(0.0f);
            for (int s = 0; s < steps; ++s) {
                const float t0 = sh::atmosphereStepT(float(s), float(steps), tMax);
                const float t1 = sh::atmosphereStepT(float(s + 1), float(steps), tMax);
                const float dt = t1 - t0;
                const vec3 p = origin + d * (0.5f * (t0 + t1));
                const float rp = glm::length(p);
                const sh::MediumSample m = sh::atmosphereMedium(a_, rp - Rb);
                const vec3 sunT = sunTransmittance(rp, glm::dot(p, sun) / rp);
                const vec3 sigmaS = m.rayleighScatter + m.mieScatter;
                L += T * sh::atmosphereSegment(sigmaS * float(sh::kIsotropicPhase) * sunT,
                                               m.extinction, dt);
                F += T * sh::atmosphereSegment(sigmaS, m.extinction, dt);
                T *= glm::exp(-m.extinction * dt);
            }
            if (ground) {
                const vec3 pg = origin + d * tMax;
                const float muG = glm::dot(glm::normalize(pg), sun);
                L += T * sunTransmittance(Rb, muG) * vec3(a_.groundAlbedo) *
                     (std::max(muG, 0.0f) / kPi);
            }
            sumL += glm::dvec3(L);
            sumF += glm::dvec3(F);
        }
    }
    const double count = double(N) * N;
    return sh::atmosphereMultiScatterSum(vec3(sumL / count), vec3(sumF / count));
}

vec3 AtmosphereReference::multiScatter(float h, float muS) const {
    const int n = sh::kMultiScatterLutSize;
    // Built on first use (it is the reference's expensive part), once even when several threads
    // ask at the same time (`meridian sky` evaluates the sky in parallel: a thread that read the
    // table while another filled it saw zeros, 20 % of the clear sky's light).
    std::call_once(*msOnce_, [&] {
        ms_.resize(size_t(n) * size_t(n));
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const vec2 hm = sh::atmosphereMultiScatterTexel(a_, float(i) / float(n - 1),
                                                                float(j) / float(n - 1));
                ms_[size_t(j) * size_t(n) + size_t(i)] = multiScatterDirect(hm.x, hm.y);
            }
    });
    // The inverse of atmosphereMultiScatterTexel (the ground row is at h = 0 in unit terms).
    return bilinear(ms_, n, n, muS * 0.5f + 0.5f, h / (a_.radii.y - a_.radii.x));
}

vec3 AtmosphereReference::skyRadiance(float r, vec3 d, vec3 sun, int steps) const {
    const float Rb = a_.radii.x;
    const vec3 origin(0.0f, 0.0f, r);
    const bool ground = sh::atmosphereHitsGround(r, d.z, Rb);
    const float tMax = ground ? sh::atmosphereDistanceToGround(r, d.z, Rb)
                              : sh::atmosphereDistanceToSphereOut(r, d.z, a_.radii.y);
    const float cosTheta = glm::dot(d, sun);
    vec3 T(1.0f);
    glm::dvec3 L(0.0);
    for (int s = 0; s < steps; ++s) {
        const float t0 = sh::atmosphereStepT(float(s), float(steps), tMax);
        const float t1 = sh::atmosphereStepT(float(s + 1), float(steps), tMax);
        const float dt = t1 - t0;
        const vec3 p = origin + d * (0.5f * (t0 + t1));
        const float rp = glm::length(p);
        const float muS = glm::dot(p, sun) / rp;
        const sh::MediumSample m = sh::atmosphereMedium(a_, rp - Rb);
        const vec3 S = sh::atmosphereSource(m, cosTheta, a_.radii.z, sunTransmittance(rp, muS),
                                            multiScatter(rp - Rb, muS));
        L += glm::dvec3(T * sh::atmosphereSegment(S, m.extinction, dt));
        T *= glm::exp(-m.extinction * dt);
    }
    return vec3(L);
}

AtmosphereReference::AirSegment AtmosphereReference::airSegment(float r, vec3 d, vec3 sun, float t0,
                                                                float t1, int steps) const {
    const float Rb = a_.radii.x;
    const vec3 origin(0.0f, 0.0f, r);
    const float cosTheta = glm::dot(d, sun);
    const double dt = double(t1 - t0) / steps;
    glm::dvec3 L(0.0), T(1.0);
    for (int s = 0; s < steps; ++s) {
        const vec3 p = origin + d * float(t0 + (s + 0.5) * dt);
        const float rp = glm::length(p);
        const float muS = glm::dot(p, sun) / rp;
        const sh::MediumSample m = sh::atmosphereMedium(a_, rp - Rb);
        const vec3 S = sh::atmosphereSource(m, cosTheta, a_.radii.z, sunTransmittance(rp, muS),
                                            multiScatter(rp - Rb, muS));
        L += T * glm::dvec3(sh::atmosphereSegment(S, m.extinction, float(dt)));
        T *= glm::exp(-glm::dvec3(m.extinction) * dt);
    }
    return {vec3(L), vec3(T)};
}

std::array<vec3, 6> AtmosphereReference::ambientCube(float r, vec3 sun, int nt, int np) const {
    static const std::array<vec3, 6> normals = {vec3(1, 0, 0),  vec3(-1, 0, 0), vec3(0, 1, 0),
                                                vec3(0, -1, 0), vec3(0, 0, 1),  vec3(0, 0, -1)};
    std::array<glm::dvec3, 6> E{};
    const double dTheta = 0.5 * kPi / nt, dPhi = 2.0 * kPi / np;
    for (int i = 0; i < nt; ++i) {
        const double theta = (i + 0.5) * dTheta;
        for (int j = 0; j < np; ++j) {
            const double phi = (j + 0.5) * dPhi;
            const vec3 w(float(std::sin(theta) * std::cos(phi)),
                         float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)));
            const glm::dvec3 L(skyRadiance(r, w, sun, 256));
            for (size_t f = 0; f < 6; ++f) {
                const double c = std::max(double(glm::dot(normals[f], w)), 0.0);
                E[f] += L * (c * std::sin(theta) * dTheta * dPhi);
            }
        }
    }
    std::array<vec3, 6> out{};
    for (size_t f = 0; f < 6; ++f) out[f] = vec3(E[f]);
    return out;
}

} // namespace meridian::render
