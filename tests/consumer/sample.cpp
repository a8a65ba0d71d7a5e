// What an engine does with include/meridian/mbake.h alone (no glm, no Meridian library): open a
// bake and evaluate the irradiance for a normal at an hour with the renderer's interpolation.
//   mbake_sample FILE X Y Z HOUR NX NY NZ [R G B]
// X, Y, Z is a probe's position (as `meridian probe --json` prints it); the sample is taken at
// that column's ground (Z - the bake's probe height), where only that probe has weight. Prints
// the normalized irradiance "R G B"; with R G B given, exits 3 unless each is within 1e-5. An
// unreadable or invalid file prints the reader's one-line error and exits 1.
#include <meridian/mbake.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
    if (argc != 9 && argc != 12) {
        std::fprintf(stderr, "usage: mbake_sample FILE X Y Z HOUR NX NY NZ [R G B]\n");
        return 2;
    }
    auto arg = [&](int i) { return std::strtof(argv[i], nullptr); };
    try {
        const meridian::mbake::File file = meridian::mbake::File::open(argv[1]);
        const float ground = arg(4) - file.header().settings.probeHeight;
        const float p[3] = {arg(2), arg(3), ground};
        const float n[3] = {arg(6), arg(7), arg(8)};
        const meridian::mbake::Sampler sampler(file);
        const meridian::mbake::Sample s = sampler.sample(p, arg(5), n);
        std::printf("%.9g %.9g %.9g (weight %.6f)\n", s.normalized[0], s.normalized[1],
                    s.normalized[2], s.weight);
        if (argc == 12)
            for (int c = 0; c < 3; ++c)
                if (!(std::fabs(s.normalized[c] - arg(9 + c)) <= 1e-5f)) {
                    std::fprintf(stderr, "channel %d: %.9g, expected %.9g\n", c, s.normalized[c],
                                 arg(9 + c));
                    return 3;
                }
        return 0;
    } catch (const meridian::mbake::Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
}
