// The procedural Caribbean colonial harbour town (docs/town.md). Layout decisions are integers
// from our own PCG32 generator on a one-metre grid; geometry is plain IEEE arithmetic. No std::
// distributions and no libm trigonometry, so a seed and size give the same bytes everywhere.
// No fused multiply-add contraction anywhere in this file, glm included (see town_mesh.cpp).
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

#include "scene/town.h"

#include "core/error.h"
#include "scene/town_mesh.h"

#include <algorithm>
#include <cmath>

namespace meridian::scene {

namespace {

using town::kAllFaces;
using town::kBottom;
using town::kEast;
using town::kNorth;
using town::kOctagon;
using town::kSouth;
using town::kTop;
using town::kWest;
using town::MeshBuilder;

// PCG32 (XSH-RR 64/32), after the reference pcg32_random_r / pcg32_srandom_r of M. E. O'Neill,
// "PCG: A Family of Simple Fast Space-Efficient Statistically Good Algorithms for Random Number
// Generation" (2014), pcg-random.org.
class Pcg32 {
  public:
    Pcg32(uint64_t seed, uint64_t stream) {
        inc_ = (stream << 1u) | 1u;
        next();
        state_ += seed;
        next();
    }
    uint32_t next() {
        const uint64_t old = state_;
        state_ = old * 6364136223846793005ull + inc_;
        const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        const uint32_t rot = static_cast<uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }
    // Uniform integer in [lo, hi] (modulo bias is below 1e-8 for our small ranges).
    int range(int lo, int hi) {
        if (hi <= lo) return lo;
        return lo + static_cast<int>(next() % static_cast<uint32_t>(hi - lo + 1));
    }
    bool chance(uint32_t num, uint32_t den) { return next() % den < num; }
    // Uniform in [0, 1) with 24 bits, exact in float.
    float unit() { return static_cast<float>(next() >> 8u) * (1.0f / 16777216.0f); }

  private:
    uint64_t state_ = 0;
    uint64_t inc_ = 0;
};

// splitmix64 finalizer (Steele, Lea, Flood, "Fast Splittable Pseudorandom Number Generators",
// OOPSLA 2014): spreads small user seeds over the 64-bit state.
uint64_t splitmix64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30u)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27u)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31u);
}

// Materials, one mesh each. Plaster colours are linear RGB with albedo (largest channel) between
// 0.3 and 0.8 so that colour bleeding shows in the probes.
enum Mat : uint32_t {
    kPlaster0 = 0, // 8 plaster colours
    kRoofTile = 8,
    kRoofTileDark,
    kFlatRoof,
    kCobble,
    kPlazaStone,
    kQuayStone,
    kGarden,
    kLimestone,
    kWood,
    kWoodDark,
    kCrate,
    kCloth0, // 5 awning cloths
    kPalmTrunk = kCloth0 + 5,
    kLeaves,
    kWater,
    kIron,
    kLanternGlass,
    kWindowGlass,
    kWindowLit,
    kDoor,
    kShutter0, // 3 painted shutters
    kMatCount = kShutter0 + 3,
};
constexpr int kPlasterCount = 8;
constexpr int kClothCount = 5;
constexpr int kShutterCount = 3;

struct MatDef {
    const char* name;
    vec3 color;
    float roughness;
    float metallic;
    vec3 emissive;
    float emissiveStrength;
};

// Warm lantern light, about 2700 K: the blackbody colour in linear sRGB, normalized to red = 1
// (from Mitchell Charity's blackbody colour table, sRGB (255, 167, 87), decoded to linear).
const vec3 kWarm2700(1.0f, 0.387f, 0.095f);

const MatDef kMaterials[kMatCount] = {
    {"plaster_white", {0.78f, 0.76f, 0.70f}, 0.9f, 0.0f, {0, 0, 0}, 1.0f},
    {"plaster_ochre", {0.72f, 0.48f, 0.16f}, 0.9f, 0.0f, {0, 0, 0}, 1.0f},
    {"plaster_terracotta", {0.70f, 0.26f, 0.15f}, 0.9f, 0.0f, {0, 0, 0}, 1.0f},
    {"plaster_sky_blue", {0.35f, 0.55f, 0.75f}, 0.9f, 0.0f, {0, 0, 0}, 1.0f},
    {"plaster_pale_green", {0.45f, 0.65f, 0.45f}, 0.9f, 0.0f, {0, 0, 0}, 1.0f},
    {"plaster_yellow", {0.80f, 0.68f, 0.22f}, 0.9f, 0.0f, {0, 0, 0}, 1.0f},
    {"plaster_coral", {0.78f, 0.42f, 0.38f}, 0.9f, 0.0f, {0, 0, 0}, 1.0f},
    {"plaster_turquoise", {0.25f, 0.60f, 0.55f}, 0.9f, 0.0f, {0, 0, 0}, 1.0f},
    {"roof_tiles", {0.55f, 0.22f, 0.12f}, 0.7f, 0.0f, {0, 0, 0}, 1.0f},
    {"roof_tiles_dark", {0.42f, 0.18f, 0.10f}, 0.7f, 0.0f, {0, 0, 0}, 1.0f},
    {"flat_roof", {0.62f, 0.60f, 0.56f}, 0.85f, 0.0f, {0, 0, 0}, 1.0f},
    {"street_cobble", {0.36f, 0.34f, 0.31f}, 0.6f, 0.0f, {0, 0, 0}, 1.0f},
    {"plaza_stone", {0.55f, 0.50f, 0.42f}, 0.6f, 0.0f, {0, 0, 0}, 1.0f},
    {"quay_stone", {0.45f, 0.43f, 0.40f}, 0.65f, 0.0f, {0, 0, 0}, 1.0f},
    {"garden_earth", {0.30f, 0.33f, 0.17f}, 0.95f, 0.0f, {0, 0, 0}, 1.0f},
    {"limestone", {0.75f, 0.72f, 0.65f}, 0.8f, 0.0f, {0, 0, 0}, 1.0f},
    {"wood", {0.40f, 0.27f, 0.15f}, 0.8f, 0.0f, {0, 0, 0}, 1.0f},
    {"wood_dark", {0.28f, 0.17f, 0.09f}, 0.75f, 0.0f, {0, 0, 0}, 1.0f},
    {"crate_wood", {0.55f, 0.42f, 0.25f}, 0.85f, 0.0f, {0, 0, 0}, 1.0f},
    {"cloth_red", {0.70f, 0.12f, 0.10f}, 0.95f, 0.0f, {0, 0, 0}, 1.0f},
    {"cloth_cream", {0.80f, 0.75f, 0.60f}, 0.95f, 0.0f, {0, 0, 0}, 1.0f},
    {"cloth_blue", {0.15f, 0.30f, 0.65f}, 0.95f, 0.0f, {0, 0, 0}, 1.0f},
    {"cloth_orange", {0.80f, 0.50f, 0.10f}, 0.95f, 0.0f, {0, 0, 0}, 1.0f},
    {"cloth_green", {0.20f, 0.50f, 0.25f}, 0.95f, 0.0f, {0, 0, 0}, 1.0f},
    {"palm_trunk", {0.35f, 0.27f, 0.18f}, 0.9f, 0.0f, {0, 0, 0}, 1.0f},
    {"leaves", {0.15f, 0.35f, 0.10f}, 0.8f, 0.0f, {0, 0, 0}, 1.0f},
    {"sea_water", {0.02f, 0.06f, 0.08f}, 0.05f, 0.0f, {0, 0, 0}, 1.0f},
    {"iron", {0.06f, 0.06f, 0.06f}, 0.5f, 0.6f, {0, 0, 0}, 1.0f},
    {"lantern_glass", {0.9f, 0.8f, 0.6f}, 0.2f, 0.0f, kWarm2700, 4.0f},
    {"window_glass", {0.05f, 0.06f, 0.07f}, 0.15f, 0.0f, {0, 0, 0}, 1.0f},
    {"window_lit", {0.60f, 0.45f, 0.25f}, 0.15f, 0.0f, kWarm2700, 1.0f},
    {"door_wood", {0.25f, 0.14f, 0.07f}, 0.7f, 0.0f, {0, 0, 0}, 1.0f},
    {"shutter_green", {0.12f, 0.35f, 0.22f}, 0.7f, 0.0f, {0, 0, 0}, 1.0f},
    {"shutter_blue", {0.10f, 0.25f, 0.50f}, 0.7f, 0.0f, {0, 0, 0}, 1.0f},
    {"shutter_brown", {0.35f, 0.20f, 0.10f}, 0.7f, 0.0f, {0, 0, 0}, 1.0f},
};

constexpr float kStorey = 3.2f;     // metres per storey
constexpr float kQuayHeight = 1.5f; // quay top above the sea
constexpr float kBelow = -2.0f;     // where quay walls, skirts and piles end under the sea

// Street sides of a lot (which of its edges face a street, the quay or a plaza).
enum Side : uint8_t { kSideS = 1, kSideE = 2, kSideN = 4, kSideW = 8 };

struct Rect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int w() const { return x1 - x0; }
    int d() const { return y1 - y0; }
    bool coversStrip(int ya, int yb) const { return y0 <= ya && y1 >= yb; }
};

struct Block {
    Rect r;
    int row = 0;
    int southStreet = 0; // width of the street (or quay) south of the block, metres
    int northStreet = 0;
    bool quayFront = false;
    bool plaza = false;
    bool closed = false;
    bool arcadeS = false, arcadeN = false;
};

// A run of whole metres [a, b) on the grid: a row of blocks (y) or a column (x).
struct Span {
    int a, b;
};

struct Lot {
    Rect r;
    uint8_t sides = 0;
    bool building = true;
};

struct Garden {
    Rect r;
    bool closed = false;
};

// A street facade in world space: points are origin + right*s + normal*out at height z; s runs
// left to right as seen from the street.
struct Facade {
    vec2 origin;
    vec2 right;
    vec2 normal;
    float length = 0.0f;
    uint32_t wallFace = 0; // the box face that touches the wall, for boxes built against it
    vec3 at(float s, float out, float z) const {
        const vec2 p = origin + right * s + normal * out;
        return vec3(p.x, p.y, z);
    }
};

// Splits a frontage into lot widths of lo..hi metres (a remainder shorter than lo is absorbed).
std::vector<int> splitFrontage(int length, Pcg32& rng, int lo = 6, int hi = 14) {
    std::vector<int> parts;
    int rest = length;
    while (rest > hi) {
        int s = rng.range(lo, hi);
        if (rest - s < lo) s = rest - lo;
        parts.push_back(s);
        rest -= s;
    }
    parts.push_back(rest);
    return parts;
}

class TownGenerator {
  public:
    explicit TownGenerator(const TownParams& params)
        : params_(params), seed_(splitmix64(params.seed)), mesh_(kMatCount) {
        si_ = static_cast<int>(std::floor(params.size));
        half_ = 0.5f * static_cast<float>(si_);
        seaDepth_ = std::clamp(static_cast<int>(0.15f * static_cast<float>(si_) + 0.5f), 6, 90);
        quayWidth_ = std::clamp(static_cast<int>(0.07f * static_cast<float>(si_) + 0.5f), 4, 14);
        yShore_ = seaDepth_;
        yTown_ = seaDepth_ + quayWidth_;
        rise_ = std::clamp(0.04f * static_cast<float>(si_), 2.0f, 20.0f);
    }

    Town run();

  private:
    Pcg32 rng(uint64_t stream) const { return Pcg32(seed_, stream); }
    float X(int ix) const { return static_cast<float>(ix) - half_; }
    float Y(int iy) const { return static_cast<float>(iy) - half_; }
    float Xf(float ix) const { return ix - half_; }
    float Yf(float iy) const { return iy - half_; }
    float ground(float y) const;

    void layout();
    std::vector<Span> layoutRows(Pcg32& r, std::vector<int>& rowStreet) const;
    std::vector<Span> layoutColumns(Pcg32& r) const;
    int mainPlazaRow(const std::vector<Span>& rows, const std::vector<Span>& cols) const;
    std::vector<Span> rowColumns(size_t ri, const std::vector<Span>& cols, bool plazaRow,
                                 int* plazaCol) const;
    int widenPlazaColumn(std::vector<Span>& rc) const;
    void addDistrictPlazas(int mainPlaza);
    void addArcadesAndCourtyards(Pcg32& r);
    void buildBlock(Block& block, uint32_t index);
    std::vector<Lot> perimeterLots(const Block& block, Pcg32& r);
    std::vector<Lot> solidLots(const Rect& b, Pcg32& r) const;
    float buildLots(const std::vector<Lot>& lots, const Block& block, Pcg32& r);
    void furnishCourtyard(const Garden& g, bool closed, Pcg32& r, float minEave);
    void addBuilding(const Lot& lot, const Block& block, Pcg32& rng, float* minEave);
    void addRoof(int type, uint32_t roofMat, uint32_t wallMat, float fx0, float fy0, float fx1,
                 float fy1, float eave);
    void addFacade(const Facade& f, uint8_t side, const Block& block, int storeys, float floor0,
                   uint32_t shutter, bool cornerLanternStart, bool cornerLanternEnd, Pcg32& rng);
    void facadeQuad(const Facade& f, float s0, float s1, float z0, float z1, float out,
                    uint32_t mat);
    void facadeBox(const Facade& f, float s0, float s1, float o0, float o1, float z0, float z1,
                   uint32_t mat, uint32_t skip);
    void buildTerrain();
    void buildSeaAndQuay();
    void buildPiers();
    void buildPlaza(const Block& block, bool main);
    void buildStall(float x0, float x1, float yFront, float yBack, float z, uint32_t cloth);

    void palm(vec3 base, Pcg32& rng);
    void tree(vec3 base, Pcg32& rng);
    void crates(vec3 base, Pcg32& rng);
    void barrel(vec3 base);
    void postLantern(vec3 base, vec2 armDir, float intensity);
    void wallLantern(const Facade& f, float s, float zArm);
    void pointLight(vec3 p, float intensity, float range);

    TownParams params_;
    uint64_t seed_;
    MeshBuilder mesh_;
    World world_;
    TownInfo info_;

    int si_ = 0;
    float half_ = 0.0f;
    int seaDepth_ = 0, quayWidth_ = 0, yShore_ = 0, yTown_ = 0;
    float rise_ = 0.0f;
    int lastColour_ = -1;

    std::vector<Block> blocks_;
    std::vector<Rect> holes_; // building footprints and plaza platforms (no terrain under them)
    std::vector<Rect> plazaRects_;
    std::vector<float> plazaHeights_;
    std::vector<Garden> gardens_;
};

float TownGenerator::ground(float y) const {
    // Smoothstep from the quay's height to quay + rise at the northern edge: flat at the harbour,
    // steepest (1.5 * rise / run) in the middle of the town.
    const float y0 = Y(yTown_);
    const float run = static_cast<float>(si_ - yTown_);
    float t = (y - y0) / run;
    t = std::clamp(t, 0.0f, 1.0f);
    return kQuayHeight + rise_ * (t * t * (3.0f - 2.0f * t));
}

// The town's layout in stages (docs/town.md). The random streams are those of the single
// function it was: rng(1) for the rows, the columns and the pick of closed courtyards, in that
// order; rng(100 + row) for a row's own streets; rng(5000 + block) for a block's arcades.
void TownGenerator::layout() {
    Pcg32 r = rng(1);
    std::vector<int> rowStreet; // width of the street north of each row
    const std::vector<Span> rows = layoutRows(r, rowStreet);
    const std::vector<Span> cols = layoutColumns(r);
    const int plazaRow = mainPlazaRow(rows, cols);
    int mainPlaza = -1;
    for (size_t ri = 0; ri < rows.size(); ++ri) {
        int plazaCol = -1;
        const std::vector<Span> rc = rowColumns(ri, cols, int(ri) == plazaRow, &plazaCol);
        for (size_t i = 0; i < rc.size(); ++i) {
            Block b;
            b.r = {rc[i].a, rows[ri].a, rc[i].b, rows[ri].b};
            b.row = int(ri);
            b.quayFront = ri == 0;
            b.southStreet = ri == 0 ? quayWidth_ : rowStreet[ri - 1];
            b.northStreet = rowStreet[ri];
            if (int(i) == plazaCol) {
                b.plaza = true;
                mainPlaza = int(blocks_.size());
            }
            blocks_.push_back(b);
        }
    }
    addDistrictPlazas(mainPlaza);
    addArcadesAndCourtyards(r);
}

// Block rows from the quay to the northern edge, each followed by an east-west street (its width
// in `rowStreet`); the last street runs along the edge.
std::vector<Span> TownGenerator::layoutRows(Pcg32& r, std::vector<int>& rowStreet) const {
    std::vector<Span> rows;
    int y = yTown_;
    while (si_ - y >= 16 + 5) {
        int depth = r.range(22, 34);
        int street = r.range(6, 10);
        if (y + depth + street + 22 + 5 > si_) {
            depth = std::min(si_ - y - 5, 40);
            street = si_ - y - depth;
        }
        rows.push_back({y, y + depth});
        rowStreet.push_back(street);
        y += depth + street;
    }
    return rows;
}

// Column lines shared by all rows (north-south streets), jittered per row by rowColumns().
std::vector<Span> TownGenerator::layoutColumns(Pcg32& r) const {
    std::vector<Span> cols;
    int x = 5;
    while (si_ - x >= 16 + 5) {
        int width = r.range(20, 38);
        int street = r.range(5, 9);
        if (x + width + street + 20 + 5 > si_) {
            width = std::min(si_ - x - 5, 44);
            street = si_ - x - width;
        }
        cols.push_back({x, x + width});
        x += width + street;
    }
    return cols;
}

// The main plaza's row: about 40% of the way up the hill; -1 for a tiny town with no room.
int TownGenerator::mainPlazaRow(const std::vector<Span>& rows,
                                const std::vector<Span>& cols) const {
    const float plazaY = static_cast<float>(yTown_) + 0.4f * static_cast<float>(si_ - yTown_);
    int plazaRow = -1;
    float best = 1e30f;
    for (size_t i = 0; i < rows.size(); ++i) {
        const float c = 0.5f * static_cast<float>(rows[i].a + rows[i].b);
        if (std::fabs(c - plazaY) < best) best = std::fabs(c - plazaY), plazaRow = int(i);
    }
    if (rows.size() * cols.size() < 4) plazaRow = -1;
    return plazaRow;
}

// Row `ri`'s blocks across: the shared columns made irregular, and in the plaza row the column
// of the main plaza (in `plazaCol`, near the middle, widened for the market).
std::vector<Span> TownGenerator::rowColumns(size_t ri, const std::vector<Span>& cols, bool plazaRow,
                                            int* plazaCol) const {
    Pcg32 rr = rng(100 + ri);
    std::vector<Span> rc = cols;
    // Irregular grid: some north-south streets stop at this row (blocks merge), the others
    // jog by a few metres at each east-west street.
    for (size_t i = 0; i + 1 < rc.size();) {
        if (rc[i + 1].b - rc[i].a <= 56 && rr.chance(1, 7)) {
            rc[i].b = rc[i + 1].b;
            rc.erase(rc.begin() + long(i) + 1);
        } else {
            ++i;
        }
    }
    for (size_t i = 0; i + 1 < rc.size(); ++i) {
        const int shift = rr.range(-5, 5);
        if (rc[i].b + shift - rc[i].a >= 16 && rc[i + 1].b - (rc[i + 1].a + shift) >= 16) {
            rc[i].b += shift;
            rc[i + 1].a += shift;
        }
    }
    // Narrow alleys cut some wide blocks in two.
    for (size_t i = 0; i < rc.size(); ++i) {
        const int w = rc[i].b - rc[i].a;
        if (w >= 36 && rr.chance(1, 3)) {
            const int a = rc[i].a + w / 2 + rr.range(-4, 4) - 2;
            const int alley = rr.range(3, 4);
            if (a - rc[i].a >= 16 && rc[i].b - (a + alley) >= 16) {
                rc.insert(rc.begin() + long(i) + 1, Span{a + alley, rc[i].b});
                rc[i].b = a;
                ++i;
            }
        }
    }
    if (plazaRow) *plazaCol = widenPlazaColumn(rc);
    return rc;
}

// The column nearest the middle of the town holds the main plaza. Makes room for the market:
// a narrow plaza block is widened into the neighbour nearer the middle. Returns its index.
int TownGenerator::widenPlazaColumn(std::vector<Span>& rc) const {
    int plazaCol = -1;
    float bestX = 1e30f;
    for (size_t i = 0; i < rc.size(); ++i) {
        const float c = 0.5f * static_cast<float>(rc[i].a + rc[i].b) - half_;
        if (std::fabs(c) < bestX) bestX = std::fabs(c), plazaCol = int(i);
    }
    if (rc[plazaCol].b - rc[plazaCol].a < 34 && rc.size() >= 2) {
        const int mid = rc[plazaCol].a + rc[plazaCol].b;
        const bool east = plazaCol + 1 < int(rc.size()) && (plazaCol == 0 || mid < si_);
        const int lo = east ? plazaCol : plazaCol - 1, hi = lo + 1;
        if (rc[hi].b - rc[lo].a <= 72) {
            rc[lo].b = rc[hi].b;
            rc.erase(rc.begin() + hi);
            plazaCol = lo;
        }
    }
    return plazaCol;
}

// Larger towns get a smaller square in each district of about 250 m (none near the main plaza,
// block `mainPlaza`).
void TownGenerator::addDistrictPlazas(int mainPlaza) {
    const int districts = si_ / 250;
    if (districts < 2 || mainPlaza < 0) return;
    const Rect& m = blocks_[mainPlaza].r;
    const float mx = 0.5f * float(m.x0 + m.x1), my = 0.5f * float(m.y0 + m.y1);
    for (int dj = 0; dj < districts; ++dj) {
        for (int di = 0; di < districts; ++di) {
            const float cx = (float(di) + 0.5f) * float(si_) / float(districts);
            const float cy = (float(dj) + 0.5f) * float(si_) / float(districts);
            if (std::fabs(cx - mx) + std::fabs(cy - my) < 150.0f) continue;
            int pick = -1;
            float bestD = 1e30f;
            for (size_t i = 0; i < blocks_.size(); ++i) {
                const Rect& br = blocks_[i].r;
                if (blocks_[i].plaza || br.w() < 18 || br.d() < 18 || blocks_[i].row == 0) continue;
                const float d = std::fabs(0.5f * float(br.x0 + br.x1) - cx) +
                                std::fabs(0.5f * float(br.y0 + br.y1) - cy);
                if (d < bestD) bestD = d, pick = int(i);
            }
            if (pick >= 0) blocks_[pick].plaza = true;
        }
    }
}

// Arcades along the quay, on plaza fronts and on some wide streets; a few blocks close round a
// courtyard that no street reaches (at least two wherever the town has room for them, picked
// with `r`).
void TownGenerator::addArcadesAndCourtyards(Pcg32& r) {
    auto facesPlaza = [&](const Block& b, bool south) {
        for (const Block& o : blocks_) {
            if (!o.plaza) continue;
            const bool across = south ? o.r.y1 + b.southStreet == b.r.y0 && o.row + 1 == b.row
                                      : b.r.y1 + b.northStreet == o.r.y0 && b.row + 1 == o.row;
            if (across && o.r.x0 < b.r.x1 && o.r.x1 > b.r.x0) return true;
        }
        return false;
    };
    std::vector<size_t> candidates;
    int closedCount = 0;
    for (size_t i = 0; i < blocks_.size(); ++i) {
        Block& b = blocks_[i];
        if (b.plaza) continue;
        Pcg32 br = rng(5000 + i);
        b.arcadeS = b.quayFront || (b.southStreet >= 8 && (facesPlaza(b, true) || br.chance(1, 2)));
        b.arcadeN = b.northStreet >= 8 && (facesPlaza(b, false) || br.chance(1, 3));
        if (std::min(b.r.w(), b.r.d()) >= 22) {
            candidates.push_back(i);
            if (br.chance(1, 4)) b.closed = true, ++closedCount;
        }
    }
    if (!candidates.empty()) {
        const size_t start = size_t(r.range(0, int(candidates.size()) - 1));
        for (size_t k = 0; closedCount < 2 && k < candidates.size(); ++k) {
            Block& b = blocks_[candidates[(start + k) % candidates.size()]];
            if (!b.closed) b.closed = true, ++closedCount;
        }
    }
}

// A block in stages: its lots (a perimeter round a garden or courtyard, or a solid block), the
// buildings and yards on them, the courtyard's furniture. One random stream, rng(10000 + index),
// drawn from in that order.
void TownGenerator::buildBlock(Block& block, uint32_t index) {
    Pcg32 r = rng(10000 + index);
    const int minDim = std::min(block.r.w(), block.r.d());
    const bool perimeter = minDim >= 22 && (block.closed || r.chance(4, 5));
    const std::vector<Lot> lots = perimeter ? perimeterLots(block, r) : solidLots(block.r, r);
    const float minEave = buildLots(lots, block, r);
    if (perimeter) furnishCourtyard(gardens_.back(), block.closed, r, minEave);
}

// Lots round the block's edge, 8..12 m deep, and the garden (or closed courtyard) they enclose
// (appended to gardens_). An open block leaves a few inner lots (not at a corner) empty.
std::vector<Lot> TownGenerator::perimeterLots(const Block& block, Pcg32& r) {
    const Rect& b = block.r;
    std::vector<Lot> lots;
    std::vector<size_t> inner; // lots that may become gaps (not at a corner)
    const int minDim = std::min(b.w(), b.d());
    const int maxDepth = std::min(12, (minDim - 6) / 2);
    const int dS = r.range(8, maxDepth), dN = r.range(8, maxDepth);
    const int dW = r.range(8, maxDepth), dE = r.range(8, maxDepth);
    auto row = [&](int y0, int y1, uint8_t side) {
        const std::vector<int> parts = splitFrontage(b.w(), r);
        int x = b.x0;
        for (size_t i = 0; i < parts.size(); ++i) {
            Lot lot;
            lot.r = {x, y0, x + parts[i], y1};
            lot.sides = side;
            if (i == 0) lot.sides |= kSideW;
            if (i + 1 == parts.size()) lot.sides |= kSideE;
            if (i != 0 && i + 1 != parts.size()) inner.push_back(lots.size());
            lots.push_back(lot);
            x += parts[i];
        }
    };
    auto column = [&](int x0, int x1, uint8_t side) {
        const int y0 = b.y0 + dS, y1 = b.y1 - dN;
        const std::vector<int> parts = splitFrontage(y1 - y0, r);
        int y = y0;
        for (int p : parts) {
            Lot lot;
            lot.r = {x0, y, x1, y + p};
            lot.sides = side;
            inner.push_back(lots.size());
            lots.push_back(lot);
            y += p;
        }
    };
    row(b.y0, b.y0 + dS, kSideS);
    row(b.y1 - dN, b.y1, kSideN);
    column(b.x0, b.x0 + dW, kSideW);
    column(b.x1 - dE, b.x1, kSideE);
    Garden g;
    g.r = {b.x0 + dW, b.y0 + dS, b.x1 - dE, b.y1 - dN};
    g.closed = block.closed;
    gardens_.push_back(g);
    if (!block.closed) {
        bool any = false;
        for (size_t i : inner)
            if (r.chance(1, 6)) lots[i].building = false, any = true;
        if (!any && !inner.empty())
            lots[inner[size_t(r.range(0, int(inner.size()) - 1))]].building = false;
    }
    return lots;
}

// A solid block: one or two rows of lots along the longer side; a few inner lots stay empty.
std::vector<Lot> TownGenerator::solidLots(const Rect& b, Pcg32& r) const {
    std::vector<Lot> lots;
    const bool alongX = b.w() >= b.d();
    const int across = alongX ? b.d() : b.w();
    const int bands = across > 16 ? 2 : 1;
    for (int band = 0; band < bands; ++band) {
        const int a0 = band == 0 ? 0 : across / 2;
        const int a1 = bands == 1 ? across : (band == 0 ? across / 2 : across);
        const std::vector<int> parts = splitFrontage(alongX ? b.w() : b.d(), r);
        int p0 = 0;
        for (size_t i = 0; i < parts.size(); ++i) {
            Lot lot;
            if (alongX) {
                lot.r = {b.x0 + p0, b.y0 + a0, b.x0 + p0 + parts[i], b.y0 + a1};
                if (band == 0) lot.sides |= kSideS;
                if (band == bands - 1) lot.sides |= kSideN;
                if (i == 0) lot.sides |= kSideW;
                if (i + 1 == parts.size()) lot.sides |= kSideE;
            } else {
                lot.r = {b.x0 + a0, b.y0 + p0, b.x0 + a1, b.y0 + p0 + parts[i]};
                if (band == 0) lot.sides |= kSideW;
                if (band == bands - 1) lot.sides |= kSideE;
                if (i == 0) lot.sides |= kSideS;
                if (i + 1 == parts.size()) lot.sides |= kSideN;
            }
            if (i != 0 && i + 1 != parts.size() && r.chance(1, 8)) lot.building = false;
            lots.push_back(lot);
            p0 += parts[i];
        }
    }
    return lots;
}

// A building on every built lot (its footprint a hole in the terrain); an empty lot is a yard
// open to the street, sometimes behind a garden wall with a gate. Returns the lowest eave.
float TownGenerator::buildLots(const std::vector<Lot>& lots, const Block& block, Pcg32& r) {
    float minEave = 1e30f;
    for (const Lot& lot : lots) {
        if (lot.building) {
            holes_.push_back(lot.r);
            addBuilding(lot, block, r, &minEave);
            continue;
        }
        const float x0 = X(lot.r.x0), x1 = X(lot.r.x1), y0 = Y(lot.r.y0), y1 = Y(lot.r.y1);
        if ((lot.sides & (kSideS | kSideN)) && !(lot.sides & (kSideE | kSideW)) && r.chance(1, 2)) {
            const bool south = (lot.sides & kSideS) != 0;
            const float wy = south ? y0 : y1 - 0.4f;
            const float g = ground(south ? y0 : y1);
            const float gate0 = 0.5f * (x0 + x1) - 1.3f, gate1 = gate0 + 2.6f;
            mesh_.box(kPlaster0 + uint32_t(r.range(0, kPlasterCount - 1)), vec3(x0, wy, g - 0.4f),
                      vec3(gate0, wy + 0.4f, g + 2.2f));
            mesh_.box(kPlaster0 + uint32_t(r.range(0, kPlasterCount - 1)),
                      vec3(gate1, wy, g - 0.4f), vec3(x1, wy + 0.4f, g + 2.2f));
        }
        const float cx = 0.5f * (x0 + x1), cy = 0.5f * (y0 + y1);
        if (r.chance(1, 2)) crates(vec3(cx - 1.0f, cy - 0.5f, ground(cy)), r);
    }
    return minEave;
}

// Courtyard furniture: a well in a closed courtyard (and a palm in a corner of a large one; the
// courtyard up to the lowest eave `minEave` is recorded in TownInfo), a tree in an open yard.
void TownGenerator::furnishCourtyard(const Garden& g, bool closed, Pcg32& r, float minEave) {
    const float gx0 = X(g.r.x0), gx1 = X(g.r.x1), gy0 = Y(g.r.y0), gy1 = Y(g.r.y1);
    const float cx = 0.5f * (gx0 + gx1), cy = 0.5f * (gy0 + gy1);
    if (closed) {
        const float gz = ground(cy);
        mesh_.frustum(kLimestone, vec3(cx, cy, gz - 0.2f), 0.7f, vec3(cx, cy, gz + 0.8f), 0.7f,
                      false, true, kWater);
        if (g.r.w() >= 12 && g.r.d() >= 12)
            palm(vec3(gx0 + 2.0f, gy0 + 2.0f, ground(gy0 + 2.0f)), r);
        Aabb court;
        court.min = vec3(gx0, gy0, ground(gy0));
        court.max = vec3(gx1, gy1, minEave);
        info_.closedCourtyards.push_back(court);
    } else if (g.r.w() >= 8 && g.r.d() >= 8 && r.chance(2, 3)) {
        if (r.chance(1, 2))
            tree(vec3(cx, cy, ground(cy)), r);
        else
            palm(vec3(cx, cy, ground(cy)), r);
    }
}

void TownGenerator::addBuilding(const Lot& lot, const Block& block, Pcg32& r, float* minEave) {
    const float x0 = X(lot.r.x0), x1 = X(lot.r.x1), y0 = Y(lot.r.y0), y1 = Y(lot.r.y1);
    const float gLow = ground(y0), gHigh = ground(y1);
    const float base = gLow - 0.5f;
    // Taller by the harbour, lower up the hill.
    const float t = static_cast<float>(lot.r.y0 - yTown_) / static_cast<float>(si_ - yTown_);
    const int extra = t < 0.3f ? 3 : (t < 0.65f ? 2 : 1);
    const int storeys = 2 + r.range(0, extra);
    const float floor0 = gHigh + 0.25f;
    const float eave = floor0 + kStorey * float(storeys) + 0.3f;
    *minEave = std::min(*minEave, eave);

    int colour = r.range(0, kPlasterCount - 1);
    if (colour == lastColour_) colour = (colour + 1) % kPlasterCount;
    lastColour_ = colour;
    const uint32_t wall = kPlaster0 + uint32_t(colour);
    const int roll = r.range(0, 99);
    const int roofType = roll < 40 ? 0 : (roll < 75 ? 1 : 2); // flat+parapet, hip, gable
    const float top = roofType == 0 ? eave + 0.9f : eave;

    // The closed shell: four walls from below the ground to the top, and a bottom face.
    mesh_.quad(wall, vec3(x0, y0, base), vec3(x1, y0, base), vec3(x1, y0, top), vec3(x0, y0, top));
    mesh_.quad(wall, vec3(x1, y0, base), vec3(x1, y1, base), vec3(x1, y1, top), vec3(x1, y0, top));
    mesh_.quad(wall, vec3(x1, y1, base), vec3(x0, y1, base), vec3(x0, y1, top), vec3(x1, y1, top));
    mesh_.quad(wall, vec3(x0, y1, base), vec3(x0, y0, base), vec3(x0, y0, top), vec3(x0, y1, top));
    mesh_.quad(wall, vec3(x0, y0, base), vec3(x0, y1, base), vec3(x1, y1, base),
               vec3(x1, y0, base));
    const uint32_t roofMat = r.chance(1, 3) ? kRoofTileDark : kRoofTile;
    addRoof(roofType, roofMat, wall, x0, y0, x1, y1, eave);

    Aabb box;
    box.min = vec3(x0, y0, base);
    box.max = vec3(x1, y1, roofType == 0 ? top : eave + 0.5f * std::min(x1 - x0, y1 - y0) * 0.5f);
    info_.buildings.push_back(box);

    const uint32_t shutter = kShutter0 + uint32_t(r.range(0, kShutterCount - 1));
    const bool lantern = r.chance(1, 5);
    const uint8_t s = lot.sides;
    const Facade south{{x0, y0}, {1, 0}, {0, -1}, x1 - x0, kNorth};
    const Facade east{{x1, y0}, {0, 1}, {1, 0}, y1 - y0, kWest};
    const Facade north{{x1, y1}, {-1, 0}, {0, 1}, x1 - x0, kSouth};
    const Facade west{{x0, y1}, {0, -1}, {-1, 0}, y1 - y0, kEast};
    // A wall lantern at a street corner goes on the level (south or north) facade.
    if (s & kSideS)
        addFacade(south, kSideS, block, storeys, floor0, shutter, lantern && (s & kSideW),
                  lantern && (s & kSideE), r);
    if (s & kSideN)
        addFacade(north, kSideN, block, storeys, floor0, shutter,
                  lantern && !(s & kSideS) && (s & kSideE),
                  lantern && !(s & kSideS) && (s & kSideW), r);
    if (s & kSideE) addFacade(east, kSideE, block, storeys, floor0, shutter, false, false, r);
    if (s & kSideW) addFacade(west, kSideW, block, storeys, floor0, shutter, false, false, r);
}

void TownGenerator::addRoof(int type, uint32_t roofMat, uint32_t wallMat, float fx0, float fy0,
                            float fx1, float fy1, float eave) {
    if (type == 0) {
        // Flat roof behind a parapet 0.9 m high and 0.3 m thick.
        const float T = eave + 0.9f, th = 0.3f;
        const float ix0 = fx0 + th, iy0 = fy0 + th, ix1 = fx1 - th, iy1 = fy1 - th;
        mesh_.quad(wallMat, vec3(fx0, fy0, T), vec3(fx1, fy0, T), vec3(ix1, iy0, T),
                   vec3(ix0, iy0, T));
        mesh_.quad(wallMat, vec3(fx1, fy0, T), vec3(fx1, fy1, T), vec3(ix1, iy1, T),
                   vec3(ix1, iy0, T));
        mesh_.quad(wallMat, vec3(fx1, fy1, T), vec3(fx0, fy1, T), vec3(ix0, iy1, T),
                   vec3(ix1, iy1, T));
        mesh_.quad(wallMat, vec3(fx0, fy1, T), vec3(fx0, fy0, T), vec3(ix0, iy0, T),
                   vec3(ix0, iy1, T));
        mesh_.quad(wallMat, vec3(ix1, iy0, eave), vec3(ix0, iy0, eave), vec3(ix0, iy0, T),
                   vec3(ix1, iy0, T));
        mesh_.quad(wallMat, vec3(ix0, iy1, eave), vec3(ix1, iy1, eave), vec3(ix1, iy1, T),
                   vec3(ix0, iy1, T));
        mesh_.quad(wallMat, vec3(ix0, iy0, eave), vec3(ix0, iy1, eave), vec3(ix0, iy1, T),
                   vec3(ix0, iy0, T));
        mesh_.quad(wallMat, vec3(ix1, iy1, eave), vec3(ix1, iy0, eave), vec3(ix1, iy0, T),
                   vec3(ix1, iy1, T));
        mesh_.quad(kFlatRoof, vec3(ix0, iy0, eave), vec3(ix1, iy0, eave), vec3(ix1, iy1, eave),
                   vec3(ix0, iy1, eave));
        return;
    }
    // Pitched roofs (pitch 1:2, about 27 degrees) as tile slabs 0.15 m thick with 0.35 m eaves,
    // over a ceiling that closes the building's shell. Built in a frame where u runs along the
    // ridge: (u, v) -> (cx + u, cy + v), or rotated by +90 degrees (keeps the winding).
    constexpr float pitch = 0.5f, over = 0.35f, thick = 0.15f;
    mesh_.quad(kFlatRoof, vec3(fx0, fy0, eave), vec3(fx1, fy0, eave), vec3(fx1, fy1, eave),
               vec3(fx0, fy1, eave));
    const float cx = 0.5f * (fx0 + fx1), cy = 0.5f * (fy0 + fy1);
    const bool alongX = fx1 - fx0 >= fy1 - fy0;
    const float U = 0.5f * (alongX ? fx1 - fx0 : fy1 - fy0);
    const float V = 0.5f * (alongX ? fy1 - fy0 : fx1 - fx0);
    auto P = [&](float u, float v, float z) {
        return alongX ? vec3(cx + u, cy + v, z) : vec3(cx - v, cy + u, z);
    };
    const float ridge = eave + V * pitch;
    const float ze = eave - over * pitch;
    const float Ue = U + over, Ve = V + over;
    auto slab = [&](vec3 a, vec3 b, vec3 c, vec3 d) { mesh_.slab(roofMat, {a, b, c, d}, thick); };
    if (type == 2) {
        // Gable: two slopes along the ridge, triangular gable walls at the ends.
        slab(P(-Ue, -Ve, ze), P(Ue, -Ve, ze), P(Ue, 0, ridge), P(-Ue, 0, ridge));
        slab(P(Ue, Ve, ze), P(-Ue, Ve, ze), P(-Ue, 0, ridge), P(Ue, 0, ridge));
        mesh_.tri(wallMat, P(-U, V, eave), P(-U, -V, eave), P(-U, 0, ridge));
        mesh_.tri(wallMat, P(U, -V, eave), P(U, V, eave), P(U, 0, ridge));
        return;
    }
    // Hip: four slopes of the same pitch; the ridge shrinks to a point on a square plan.
    const float ru = std::max(U - V, 0.0f);
    slab(P(-Ue, -Ve, ze), P(Ue, -Ve, ze), P(ru, 0, ridge), P(-ru, 0, ridge));
    slab(P(Ue, Ve, ze), P(-Ue, Ve, ze), P(-ru, 0, ridge), P(ru, 0, ridge));
    slab(P(Ue, -Ve, ze), P(Ue, Ve, ze), P(ru, 0, ridge), P(ru, 0, ridge));
    slab(P(-Ue, Ve, ze), P(-Ue, -Ve, ze), P(-ru, 0, ridge), P(-ru, 0, ridge));
}

void TownGenerator::facadeQuad(const Facade& f, float s0, float s1, float z0, float z1, float out,
                               uint32_t mat) {
    mesh_.quad(mat, f.at(s0, out, z0), f.at(s1, out, z0), f.at(s1, out, z1), f.at(s0, out, z1));
}

void TownGenerator::facadeBox(const Facade& f, float s0, float s1, float o0, float o1, float z0,
                              float z1, uint32_t mat, uint32_t skip) {
    const vec3 a = f.at(s0, o0, z0), b = f.at(s1, o1, z1);
    mesh_.box(mat, glm::min(a, b), glm::max(a, b), kAllFaces & ~skip);
}

void TownGenerator::addFacade(const Facade& f, uint8_t side, const Block& block, int storeys,
                              float floor0, uint32_t shutter, bool lanternStart, bool lanternEnd,
                              Pcg32& r) {
    const float L = f.length;
    auto groundAt = [&](float s, float out) { return ground(f.at(s, out, 0.0f).y); };
    auto floorZ = [&](int k) { return floor0 + kStorey * float(k); };

    // Arcade: a colonnade carrying a roof over the pavement, on level (south/north) fronts.
    const bool arcade = (side == kSideS && block.arcadeS) || (side == kSideN && block.arcadeN);
    if (arcade) {
        const float depth = block.quayFront && side == kSideS ? 3.0f : 2.4f;
        const float g = groundAt(0.0f, 0.0f);
        const float under = g + 3.6f;
        facadeBox(f, 0.0f, L, 0.0f, depth, under, under + 0.35f, kLimestone, f.wallFace);
        const int n = std::max(2, static_cast<int>(L / 3.2f + 0.5f) + 1);
        for (int i = 0; i < n; ++i) {
            const float sc = 0.25f + float(i) * (L - 0.5f) / float(n - 1);
            facadeBox(f, sc - 0.22f, sc + 0.22f, depth - 0.44f, depth, groundAt(sc, depth) - 0.2f,
                      under, kLimestone, kTop);
        }
        Aabb o;
        const vec3 a = f.at(0.3f, 0.0f, g), b = f.at(L - 0.3f, depth - 0.5f, under);
        o.min = glm::min(a, b);
        o.max = glm::max(a, b);
        o.min.z = groundAt(0.5f * L, 0.5f * (depth - 0.5f));
        o.max.z = under;
        info_.overhangs.push_back(o);
    }

    int nWin = static_cast<int>((L - 0.8f) / 3.0f);
    if (nWin < 1 && L >= 2.6f) nWin = 1;
    const float spacing = nWin > 0 ? L / float(nWin) : L;
    const int door = nWin / 2;
    // Balconies: a long gallery on the first floor, or single balconies under some windows.
    const bool gallery = !arcade && storeys >= 2 && r.chance(1, 6);
    for (int j = 0; j < nWin; ++j) {
        const float sj = spacing * (float(j) + 0.5f);
        for (int k = 0; k < storeys; ++k) {
            if (k == 0) {
                const float g = groundAt(sj, 0.0f);
                if (arcade) {
                    facadeQuad(f, sj - 0.8f, sj + 0.8f, g, g + 2.8f, 0.04f, kDoor);
                    continue;
                }
                if (j == door) {
                    facadeQuad(f, sj - 0.65f, sj + 0.65f, g, g + 2.5f, 0.04f, kDoor);
                    continue;
                }
            }
            const float z0 = floorZ(k) + (k == 0 ? 0.8f : 0.9f), z1 = z0 + 1.7f;
            const bool lit = k >= 1 && r.chance(1, 90);
            facadeQuad(f, sj - 0.5f, sj + 0.5f, z0, z1, 0.03f, lit ? kWindowLit : kWindowGlass);
            facadeQuad(f, sj - 1.05f, sj - 0.52f, z0, z1, 0.05f, shutter);
            facadeQuad(f, sj + 0.52f, sj + 1.05f, z0, z1, 0.05f, shutter);
            ++info_.windowCount;
            if (lit) {
                Light light;
                light.type = Light::Type::Spot;
                light.position = f.at(sj, 0.45f, 0.5f * (z0 + z1));
                light.direction = vec3(f.normal * 0.8f, -0.6f);
                light.color = kWarm2700;
                light.intensity = 60.0f;
                light.range = 10.0f;
                light.innerConeAngle = 0.45f;
                light.outerConeAngle = 0.95f;
                light.nightOnly = true;
                world_.lights.push_back(light);
            }
        }
    }
    auto balcony = [&](float s0, float s1, float depth, int k, uint32_t slabMat, bool record) {
        const float z = floorZ(k);
        facadeBox(f, s0, s1, 0.0f, depth, z - 0.18f, z, slabMat, f.wallFace);
        facadeBox(f, s0, s1, depth - 0.05f, depth, z, z + 1.0f, kIron, 0);
        facadeBox(f, s0, s0 + 0.05f, 0.0f, depth - 0.05f, z, z + 1.0f, kIron, f.wallFace);
        facadeBox(f, s1 - 0.05f, s1, 0.0f, depth - 0.05f, z, z + 1.0f, kIron, f.wallFace);
        if (!record) return;
        Aabb o;
        const vec3 a = f.at(s0 + 0.1f, 0.0f, 0.0f), b = f.at(s1 - 0.1f, depth, 0.0f);
        o.min = glm::min(a, b);
        o.max = glm::max(a, b);
        o.min.z = groundAt(0.5f * (s0 + s1), 0.5f * depth);
        o.max.z = z - 0.18f;
        info_.overhangs.push_back(o);
    };
    if (gallery) balcony(0.3f, L - 0.3f, 1.2f, 1, kWood, true);
    if (storeys >= 3 || gallery) {
        const int kStart = gallery || arcade ? 2 : 1;
        for (int j = 0; j < nWin; ++j) {
            if (!r.chance(1, 3)) continue;
            const float sj = spacing * (float(j) + 0.5f);
            const float s0 = std::max(0.2f, sj - 1.1f), s1 = std::min(L - 0.2f, sj + 1.1f);
            bool first = !gallery && !arcade;
            for (int k = kStart; k < storeys; ++k) {
                if (!r.chance(2, 3)) continue;
                balcony(s0, s1, 1.0f, k, kLimestone, first);
                first = false;
            }
        }
    }
    const float g = groundAt(0.0f, 0.0f);
    if (lanternStart && L > 3.0f) wallLantern(f, 0.9f, g + 3.0f);
    if (lanternEnd && L > 3.0f) wallLantern(f, L - 0.9f, g + 3.0f);
}

void TownGenerator::buildTerrain() {
    // The ground is strips running east-west between the strip lines (every 2 m plus every edge
    // of a footprint, plaza or courtyard), cut around building footprints and plazas so each
    // building's shell is empty inside. The height depends on y only, so strips are flat in x.
    std::vector<int> ys;
    for (int y = yShore_; y <= si_; y += 2) ys.push_back(y);
    ys.push_back(si_);
    ys.push_back(yTown_);
    for (const Rect& h : holes_) ys.push_back(h.y0), ys.push_back(h.y1);
    for (const Garden& g : gardens_) ys.push_back(g.r.y0), ys.push_back(g.r.y1);
    for (const Rect& p : plazaRects_) ys.push_back((p.y0 + p.y1) / 2);
    std::sort(ys.begin(), ys.end());
    ys.erase(std::unique(ys.begin(), ys.end()), ys.end());

    std::vector<int> xs;
    std::vector<Rect> activeHoles;
    std::vector<Garden> activeGardens;
    for (size_t si = 0; si + 1 < ys.size(); ++si) {
        const int ya = ys[si], yb = ys[si + 1];
        const float wa = Y(ya), wb = Y(yb);
        const float za = ground(wa), zb = ground(wb);
        xs.clear();
        activeHoles.clear();
        activeGardens.clear();
        for (int x = 0; x <= si_; x += 16) xs.push_back(x);
        xs.push_back(si_);
        for (const Rect& h : holes_)
            if (h.coversStrip(ya, yb))
                xs.push_back(h.x0), xs.push_back(h.x1), activeHoles.push_back(h);
        for (const Garden& g : gardens_)
            if (g.r.coversStrip(ya, yb))
                xs.push_back(g.r.x0), xs.push_back(g.r.x1), activeGardens.push_back(g);
        std::sort(xs.begin(), xs.end());
        xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
        for (size_t xi = 0; xi + 1 < xs.size(); ++xi) {
            const int xa = xs[xi], xb = xs[xi + 1];
            bool hole = false;
            for (const Rect& h : activeHoles)
                if (h.x0 <= xa && h.x1 >= xb) hole = true;
            if (hole) continue;
            uint32_t mat = yb <= yTown_ ? kQuayStone : kCobble;
            bool closed = false;
            for (const Garden& g : activeGardens)
                if (g.r.x0 <= xa && g.r.x1 >= xb) mat = kGarden, closed = g.closed;
            mesh_.quad(mat, vec3(X(xa), wa, za), vec3(X(xb), wa, za), vec3(X(xb), wb, zb),
                       vec3(X(xa), wb, zb));
            const float area = float((xb - xa) * (yb - ya));
            (closed ? info_.closedGroundArea : info_.openGroundArea) += area;
        }
        // Retaining walls on the east and west sides of the plazas: between the flat platform and
        // the sloping street, facing whichever side is open.
        for (size_t p = 0; p < plazaRects_.size(); ++p) {
            const Rect& pr = plazaRects_[p];
            if (!pr.coversStrip(ya, yb)) continue;
            const float hp = plazaHeights_[p];
            const float xw = X(pr.x0), xe = X(pr.x1);
            if (za <= hp && zb <= hp) {
                mesh_.quad(kLimestone, vec3(xw, wb, zb), vec3(xw, wa, za), vec3(xw, wa, hp),
                           vec3(xw, wb, hp));
                mesh_.quad(kLimestone, vec3(xe, wa, za), vec3(xe, wb, zb), vec3(xe, wb, hp),
                           vec3(xe, wa, hp));
            } else {
                mesh_.quad(kLimestone, vec3(xw, wa, hp), vec3(xw, wb, hp), vec3(xw, wb, zb),
                           vec3(xw, wa, za));
                mesh_.quad(kLimestone, vec3(xe, wb, hp), vec3(xe, wa, hp), vec3(xe, wa, za),
                           vec3(xe, wb, zb));
            }
        }
        // Skirts down the town's west and east edges.
        const float xw = X(0), xe = X(si_);
        mesh_.quad(kQuayStone, vec3(xw, wb, kBelow), vec3(xw, wa, kBelow), vec3(xw, wa, za),
                   vec3(xw, wb, zb));
        mesh_.quad(kQuayStone, vec3(xe, wa, kBelow), vec3(xe, wb, kBelow), vec3(xe, wb, zb),
                   vec3(xe, wa, za));
    }
    const float yn = Y(si_), zn = ground(yn);
    for (int x = 0; x < si_; x += 16) {
        const float xa = X(x), xb = X(std::min(x + 16, si_));
        mesh_.quad(kQuayStone, vec3(xb, yn, kBelow), vec3(xa, yn, kBelow), vec3(xa, yn, zn),
                   vec3(xb, yn, zn));
    }
}

void TownGenerator::buildSeaAndQuay() {
    const float ys = Y(yShore_);
    mesh_.tiledRectZ(kWater, X(0), Y(0), X(si_), ys, 0.0f, true, 16.0f);
    for (int x = 0; x < si_; x += 16) {
        const float xa = X(x), xb = X(std::min(x + 16, si_));
        mesh_.quad(kQuayStone, vec3(xa, ys, kBelow), vec3(xb, ys, kBelow),
                   vec3(xb, ys, kQuayHeight), vec3(xa, ys, kQuayHeight));
    }
    // Along the quay: bollards at the edge, lanterns and palms in alternation, and cargo.
    Pcg32 r = rng(3);
    for (int x = 6; x + 6 <= si_; x += 10) {
        const float xx = X(x);
        mesh_.frustum(kIron, vec3(xx, ys + 0.45f, kQuayHeight - 0.1f), 0.16f,
                      vec3(xx, ys + 0.45f, kQuayHeight + 0.45f), 0.13f, false, true, kIron);
    }
    for (int x = 12; x + 12 <= si_; x += 24) {
        postLantern(vec3(X(x), ys + 1.4f, kQuayHeight), vec2(0.0f, 1.0f), 150.0f);
        if (quayWidth_ >= 10) palm(vec3(X(x + 12), ys + 5.0f, kQuayHeight), r);
    }
}

void TownGenerator::buildPiers() {
    if (seaDepth_ < 12) return;
    Pcg32 r = rng(2);
    const int n = std::max(1, si_ / 65);
    const int slot = si_ / n;
    const float ys = Y(yShore_);
    const float deck = kQuayHeight - 0.05f;
    for (int i = 0; i < n; ++i) {
        const int pw = r.range(4, 6);
        const int px = i * slot + r.range(4, std::max(4, slot - pw - 4));
        const int len = std::min(
            std::clamp(static_cast<int>(float(seaDepth_) * (0.5f + 0.35f * r.unit())), 6, 60),
            seaDepth_ - 3);
        const float x0 = X(px), x1 = X(px + pw), y0 = ys - float(len);
        mesh_.box(kWood, vec3(x0, y0, deck - 0.3f), vec3(x1, ys, deck), kAllFaces & ~kNorth);
        for (int k = 0; k * 4 <= len - 1; ++k) {
            const float py = y0 + 0.2f + 4.0f * float(k);
            mesh_.box(kWoodDark, vec3(x0 + 0.1f, py, kBelow),
                      vec3(x0 + 0.45f, py + 0.35f, deck - 0.3f), kAllFaces & ~kTop);
            mesh_.box(kWoodDark, vec3(x1 - 0.45f, py, kBelow),
                      vec3(x1 - 0.1f, py + 0.35f, deck - 0.3f), kAllFaces & ~kTop);
        }
        postLantern(vec3(x0 + 0.3f, y0 + 0.3f, deck), vec2(1.0f, 0.0f), 180.0f);
        postLantern(vec3(x1 - 0.3f, y0 + 0.3f, deck), vec2(-1.0f, 0.0f), 180.0f);
        for (float y = y0 + 14.0f; y < ys - 4.0f; y += 14.0f)
            postLantern(vec3(x0 + 0.3f, y, deck), vec2(1.0f, 0.0f), 150.0f);
        mesh_.frustum(kIron, vec3(0.5f * (x0 + x1), y0 + 0.5f, deck - 0.05f), 0.16f,
                      vec3(0.5f * (x0 + x1), y0 + 0.5f, deck + 0.45f), 0.13f, false, true, kIron);
        if (r.chance(1, 2)) crates(vec3(x0 + 1.2f, y0 + 0.5f * float(len), deck), r);
        // Cargo waiting on the quay beside the pier.
        crates(vec3(x1 + 2.0f, ys + 2.2f, kQuayHeight), r);
        Aabb a;
        a.min = vec3(x0, y0, deck - 0.3f);
        a.max = vec3(x1, ys, deck);
        info_.piers.push_back(a);
        info_.openGroundArea += float(pw * len);
    }
}

void TownGenerator::buildStall(float x0, float x1, float yFront, float yBack, float z,
                               uint32_t cloth) {
    const float dir = yBack > yFront ? 1.0f : -1.0f;
    auto yAt = [&](float d) { return yFront + dir * d; };
    const float ya = std::min(yAt(0.2f), yAt(0.95f)), yb = std::max(yAt(0.2f), yAt(0.95f));
    mesh_.box(kWood, vec3(x0 + 0.15f, ya, z - 0.05f), vec3(x1 - 0.15f, yb, z + 0.85f));
    const float depth = std::fabs(yBack - yFront);
    for (int c = 0; c < 4; ++c) {
        const float px = c & 1 ? x1 - 0.08f : x0;
        const bool back = c >= 2;
        const float py = back ? yBack : yFront;
        const float h = back ? 2.13f : 2.43f;
        mesh_.box(kWood, vec3(px, std::min(py, py - dir * 0.08f), z - 0.05f),
                  vec3(px + 0.08f, std::max(py, py - dir * 0.08f), z + h), kAllFaces & ~kBottom);
    }
    // The awning slopes from the front (higher, over the customer) to the back.
    const float yf = yFront - dir * 0.4f, ybk = yBack + dir * 0.1f;
    const float zf = z + 2.47f, zb = z + 2.47f - 0.3f * (depth + 0.5f) / depth;
    const float ys0 = std::min(yf, ybk), ys1 = std::max(yf, ybk);
    const float z0 = dir > 0 ? zf : zb, z1 = dir > 0 ? zb : zf;
    mesh_.slab(cloth,
               {vec3(x0 - 0.1f, ys0, z0), vec3(x1 + 0.1f, ys0, z0), vec3(x1 + 0.1f, ys1, z1),
                vec3(x0 - 0.1f, ys1, z1)},
               0.04f);
}

void TownGenerator::buildPlaza(const Block& block, bool main) {
    const Rect& p = block.r;
    Pcg32 r = rng(20000 + uint64_t(p.x0) * 4096u + uint64_t(p.y0));
    const int yc = (p.y0 + p.y1) / 2;
    const float hp = ground(Y(yc));
    const float x0 = X(p.x0), x1 = X(p.x1), y0 = Y(p.y0), y1 = Y(p.y1);
    mesh_.tiledRectZ(kPlazaStone, x0, y0, x1, y1, hp, true, 8.0f);
    // Retaining walls south (the plaza stands above the street) and north (the street above it).
    const float zs = ground(y0), zn = ground(y1);
    for (float xa = x0; xa < x1; xa += 16.0f) {
        const float xb = std::min(xa + 16.0f, x1);
        mesh_.quad(kLimestone, vec3(xa, y0, zs), vec3(xb, y0, zs), vec3(xb, y0, hp),
                   vec3(xa, y0, hp));
        mesh_.quad(kLimestone, vec3(xa, y1, hp), vec3(xb, y1, hp), vec3(xb, y1, zn),
                   vec3(xa, y1, zn));
    }
    // Stairs: down into the street to the south, up to the street to the north (inside the plaza).
    const float cx = X((p.x0 + p.x1) / 2);
    const float sx0 = cx - 2.5f, sx1 = cx + 2.5f, run = 0.3f;
    {
        const int street = block.row == 0 ? quayWidth_ : block.southStreet;
        int n = std::max(1, static_cast<int>((hp - zs) / 0.16f) + 1);
        n = std::max(1, static_cast<int>((hp - ground(y0 - run * float(n))) / 0.16f) + 1);
        const int maxSteps = std::max(2, static_cast<int>((float(street) - 2.5f) / run) + 1);
        n = std::min(n, maxSteps);
        const float foot = ground(y0 - run * float(n - 1));
        for (int i = 0; i + 1 < n; ++i) {
            const float top = hp - (hp - foot) * float(i + 1) / float(n);
            const float ya = y0 - run * float(i + 1), yb = y0 - run * float(i);
            mesh_.box(kLimestone, vec3(sx0, ya, ground(ya) - 0.2f), vec3(sx1, yb, top),
                      kAllFaces & ~(kNorth | kBottom));
        }
    }
    {
        const float up = zn - hp;
        const int n = std::max(1, static_cast<int>(up / 0.16f) + 1);
        for (int i = 0; i < n; ++i) {
            const float top = hp + up * float(i + 1) / float(n);
            const float ya = y1 - run * float(n - i), yb = y1 - run * float(n - i - 1);
            mesh_.box(kLimestone, vec3(sx0, ya, hp - 0.1f), vec3(sx1, yb, top),
                      kAllFaces & ~(kNorth | kBottom));
        }
    }
    Aabb a;
    a.min = vec3(x0, y0, std::min(zs, hp));
    a.max = vec3(x1, y1, hp);
    info_.plazas.push_back(a);
    info_.openGroundArea += float(p.w() * p.d());

    const float ccx = 0.5f * (x0 + x1), ccy = 0.5f * (y0 + y1);
    if (main || r.chance(1, 2)) {
        // Fountain: a basin of water with a column and a bowl.
        mesh_.frustum(kLimestone, vec3(ccx, ccy, hp - 0.05f), 2.6f, vec3(ccx, ccy, hp + 0.55f),
                      2.6f, false, true, kWater);
        mesh_.frustum(kLimestone, vec3(ccx, ccy, hp + 0.5f), 0.3f, vec3(ccx, ccy, hp + 1.8f), 0.25f,
                      false, false, kLimestone);
        mesh_.frustum(kLimestone, vec3(ccx, ccy, hp + 1.8f), 0.3f, vec3(ccx, ccy, hp + 2.1f), 1.1f,
                      true, true, kWater);
    } else {
        tree(vec3(ccx, ccy, hp), r);
    }
    for (int c = 0; c < 4; ++c)
        palm(vec3(c & 1 ? x1 - 2.5f : x0 + 2.5f, c & 2 ? y1 - 2.5f : y0 + 2.5f, hp), r);
    // Lanterns round the edge, clear of the corner palms and the stairs.
    for (float x = x0 + 6.0f; x <= x1 - 6.0f; x += 10.0f) {
        if (std::fabs(x - cx) < 4.0f) continue;
        postLantern(vec3(x, y0 + 1.0f, hp), vec2(0.0f, 1.0f), 120.0f);
        postLantern(vec3(x, y1 - 1.0f, hp), vec2(0.0f, -1.0f), 120.0f);
    }
    for (float y = y0 + 8.0f; y <= y1 - 8.0f; y += 12.0f) {
        postLantern(vec3(x0 + 1.0f, y, hp), vec2(1.0f, 0.0f), 120.0f);
        postLantern(vec3(x1 - 1.0f, y, hp), vec2(-1.0f, 0.0f), 120.0f);
    }
    // Market stalls in rows in the southern half, awnings of coloured cloth.
    if (main || r.chance(1, 2)) {
        const float rowA = y0 + 3.5f, rowB = y0 + 10.0f;
        // Neighbouring stalls never share a colour: the colour steps through the palette.
        uint32_t colour = uint32_t(r.range(0, kClothCount - 1));
        auto nextCloth = [&] { return kCloth0 + (colour++ % uint32_t(kClothCount)); };
        for (float x = x0 + 4.5f; x + 3.0f <= x1 - 4.5f; x += 4.3f) {
            if (rowA + 2.5f < ccy - 3.2f)
                buildStall(x, x + 3.0f, rowA, rowA + 2.5f, hp, nextCloth());
            if (rowB < ccy - 3.2f) buildStall(x, x + 3.0f, rowB, rowB - 2.5f, hp, nextCloth());
            if (r.chance(1, 3)) barrel(vec3(x + 3.6f, rowA + 1.0f, hp));
        }
        crates(vec3(x1 - 5.5f, y0 + 3.5f, hp), r);
    }
}

void TownGenerator::palm(vec3 base, Pcg32& r) {
    const float height = 6.0f + 0.1f * float(r.range(0, 30));
    // One draw per statement: the order in which a compiler evaluates operands is unspecified.
    const int leanDir = r.range(0, 7);
    const float leanLength = 0.2f + 0.1f * float(r.range(0, 5));
    const vec2 lean = kOctagon[size_t(leanDir)] * leanLength;
    const vec3 top = base + vec3(lean, height);
    mesh_.frustum(kPalmTrunk, base - vec3(0, 0, 0.2f), 0.2f, top, 0.13f, false, true, kPalmTrunk);
    // Eight fronds rising briefly from the crown, then drooping to their tips.
    const int turn = r.range(0, 1);
    for (int k = 0; k < 8; ++k) {
        vec2 d = kOctagon[size_t(k)];
        if (turn) d = glm::normalize(d + kOctagon[size_t((k + 1) & 7)]);
        const vec2 perp(-d.y, d.x);
        const float len = 2.6f + 0.1f * float(r.range(0, 6));
        const vec3 mid = top + vec3(d * (0.5f * len), 0.35f);
        const vec3 tip = top + vec3(d * len, -0.9f - 0.1f * float(r.range(0, 4)));
        auto at = [&](vec3 c, float w, float side) { return c + vec3(perp * (w * side), 0.0f); };
        mesh_.slab(kLeaves,
                   {at(top, 0.15f, -1), at(mid, 0.45f, -1), at(mid, 0.45f, 1), at(top, 0.15f, 1)},
                   0.05f);
        mesh_.slab(kLeaves,
                   {at(mid, 0.45f, -1), at(tip, 0.08f, -1), at(tip, 0.08f, 1), at(mid, 0.45f, 1)},
                   0.05f);
    }
}

void TownGenerator::tree(vec3 base, Pcg32& r) {
    const float s = 0.9f + 0.05f * float(r.range(0, 6));
    mesh_.frustum(kPalmTrunk, base - vec3(0, 0, 0.2f), 0.22f, base + vec3(0, 0, 2.6f * s), 0.16f,
                  false, false, kPalmTrunk);
    mesh_.frustum(kLeaves, base + vec3(0, 0, 2.2f * s), 0.9f * s, base + vec3(0, 0, 3.4f * s),
                  2.3f * s, true, false, kLeaves);
    mesh_.frustum(kLeaves, base + vec3(0, 0, 3.4f * s), 2.3f * s, base + vec3(0, 0, 4.6f * s),
                  2.0f * s, false, false, kLeaves);
    mesh_.frustum(kLeaves, base + vec3(0, 0, 4.6f * s), 2.0f * s, base + vec3(0, 0, 5.6f * s),
                  0.8f * s, false, true, kLeaves);
}

void TownGenerator::barrel(vec3 base) {
    mesh_.frustum(kWoodDark, base, 0.3f, base + vec3(0, 0, 0.95f), 0.3f, false, true, kWoodDark);
}

void TownGenerator::crates(vec3 base, Pcg32& r) {
    const int n = r.range(2, 5);
    float x = base.x;
    for (int i = 0; i < n; ++i) {
        const float s = 0.1f * float(r.range(6, 10));
        mesh_.box(kCrate, vec3(x, base.y, base.z - 0.05f), vec3(x + s, base.y + s, base.z + s),
                  kAllFaces & ~kBottom);
        if (r.chance(1, 3)) {
            const float t = s - 0.2f;
            mesh_.box(kCrate, vec3(x + 0.1f, base.y + 0.1f, base.z + s),
                      vec3(x + 0.1f + t, base.y + 0.1f + t, base.z + s + t), kAllFaces & ~kBottom);
        }
        x += s + 0.15f;
    }
    const int barrels = r.range(0, 2);
    for (int i = 0; i < barrels; ++i)
        barrel(vec3(base.x + 0.35f + 0.7f * float(i), base.y + 1.5f, base.z - 0.05f));
}

void TownGenerator::pointLight(vec3 p, float intensity, float range) {
    Light light;
    light.type = Light::Type::Point;
    light.position = p;
    light.color = kWarm2700;
    light.intensity = intensity;
    light.range = range;
    light.nightOnly = true;
    world_.lights.push_back(light);
}

void TownGenerator::postLantern(vec3 b, vec2 dir, float intensity) {
    // A post with an arm; the lantern hangs from the arm's tip and the light sits just below the
    // glass, outside every surface, so it is not shadowed by its own lantern.
    mesh_.box(kIron, vec3(b.x - 0.07f, b.y - 0.07f, b.z - 0.2f),
              vec3(b.x + 0.07f, b.y + 0.07f, b.z + 3.35f));
    const vec2 tip = vec2(b) + dir * 0.55f;
    const vec2 from = vec2(b) + dir * 0.07f, to = tip - dir * 0.13f;
    const vec2 perp = vec2(std::fabs(dir.y), std::fabs(dir.x)) * 0.025f;
    mesh_.box(kIron, vec3(glm::min(from, to) - perp, b.z + 3.26f),
              vec3(glm::max(from, to) + perp, b.z + 3.31f));
    mesh_.box(kIron, vec3(tip - 0.17f, b.z + 3.25f), vec3(tip + 0.17f, b.z + 3.32f));
    mesh_.box(kLanternGlass, vec3(tip - 0.13f, b.z + 2.85f), vec3(tip + 0.13f, b.z + 3.25f),
              kAllFaces & ~kTop);
    pointLight(vec3(tip, b.z + 2.77f), intensity, 15.0f);
}

void TownGenerator::wallLantern(const Facade& f, float s, float zArm) {
    facadeBox(f, s - 0.025f, s + 0.025f, 0.0f, 0.43f, zArm - 0.025f, zArm + 0.025f, kIron,
              f.wallFace);
    facadeBox(f, s - 0.17f, s + 0.17f, 0.43f, 0.77f, zArm - 0.03f, zArm + 0.04f, kIron, 0);
    facadeBox(f, s - 0.13f, s + 0.13f, 0.47f, 0.73f, zArm - 0.43f, zArm - 0.03f, kLanternGlass,
              kTop);
    pointLight(f.at(s, 0.6f, zArm - 0.51f), 100.0f, 12.0f);
}

Town TownGenerator::run() {
    layout();
    for (uint32_t i = 0; i < blocks_.size(); ++i) {
        Block& b = blocks_[i];
        if (b.plaza) {
            plazaRects_.push_back(b.r);
            plazaHeights_.push_back(ground(Y((b.r.y0 + b.r.y1) / 2)));
            holes_.push_back(b.r);
            buildPlaza(b, plazaRects_.size() == 1 || b.r.w() >= 28);
        } else {
            buildBlock(b, i);
        }
    }
    buildTerrain();
    buildSeaAndQuay();
    buildPiers();

    for (uint32_t m = 0; m < kMatCount; ++m) {
        const MatDef& d = kMaterials[m];
        Material mat;
        mat.name = d.name;
        mat.baseColor = vec4(d.color, 1.0f);
        mat.roughness = d.roughness;
        mat.metallic = d.metallic;
        mat.emissive = d.emissive;
        mat.emissiveStrength = d.emissiveStrength;
        world_.materials.push_back(mat);
    }
    mesh_.moveInto(world_);
    world_.seaLevel = 0.0f;
    world_.hasSea = true;

    info_.halfSize = half_;
    info_.shoreY = Y(yShore_);
    info_.quayNorthY = Y(yTown_);
    info_.quayHeight = kQuayHeight;
    info_.hillRise = rise_;

    world_.identity.kind = "town";
    world_.identity.seed = params_.seed;
    world_.identity.size = params_.size;
    world_.identity.path.clear();
    world_.identity.contentHash = hashWorld(world_);
    return Town{std::move(world_), std::move(info_)};
}

} // namespace

float TownInfo::groundHeight(float y) const {
    const float run = halfSize - quayNorthY;
    float t = run > 0.0f ? (y - quayNorthY) / run : 0.0f;
    t = std::clamp(t, 0.0f, 1.0f);
    return quayHeight + hillRise * (t * t * (3.0f - 2.0f * t));
}

Town generateTownWithInfo(const TownParams& params) {
    if (!std::isfinite(params.size) || params.size < 40.0f || params.size > 5000.0f)
        fail("town size {} m: must be between 40 and 5000", params.size);
    TownGenerator generator(params);
    return generator.run();
}

World generateTown(const TownParams& params) {
    return generateTownWithInfo(params).world;
}

} // namespace meridian::scene
