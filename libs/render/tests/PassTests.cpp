// The frame as a list of passes: their order, what each reads and writes, and the timing by their names.
#include <set>

#include "RenderTestUtil.h"

using namespace arlight;
using namespace arlight::render;
using namespace arlight::render::testing;

TEST_F(RenderTest, FramePassesReadOnlyInputsOrWhatAnEarlierPassWrote) {
    Renderer r;
    const std::vector<PassInfo> passes = r.framePasses();
    std::vector<std::string> names;
    for (const PassInfo& p : passes) names.push_back(p.name);
    EXPECT_EQ(names,
              (std::vector<std::string>{"sh projection", "ambient occlusion", "shadow maps", "background",
                                        "object and ground", "msaa resolve", "post chain"}));
    // What the scene gives the renderer; everything else a pass reads, an earlier pass wrote.
    const std::set<std::string> inputs = {
        "residual environment", "environment", "lights",           "plate",
        "object mesh",          "ground",      "prefiltered cube", "dfg table"};
    std::set<std::string> written;
    for (const PassInfo& p : passes) {
        EXPECT_FALSE(p.writes.empty()) << p.name;
        for (const std::string& in : p.reads)
            EXPECT_TRUE(inputs.count(in) || written.count(in))
                << p.name << " reads '" << in << "' before any pass writes it";
        written.insert(p.writes.begin(), p.writes.end());
    }
}

TEST_F(RenderTest, EveryPassIsTimedByItsName) {
    Renderer r;
    r.resize(64, 48, 1);
    envmap::EnvMap env(ImageRGB(64, 32, glm::vec3(1.0f)), envmap::Projection::LatLong);
    EnvironmentSettings settings;
    settings.specularSize = 8, settings.specularLevels = 2, settings.specularSamples = 4;
    r.setEnvironment(env, settings);
    r.setMesh(io::uvSphere(1.0f, 16, 8), glm::mat4(1.0f));
    r.setPost(post::PostSettings{});
    r.setTiming(true);
    r.render(frontCamera());
    const PassTimings wall = r.lastTimings(), gpuTime = r.lastGpuTimings();
    ASSERT_EQ(wall.passes.size(), r.framePasses().size());
    for (std::size_t i = 0; i < wall.passes.size(); ++i) {
        EXPECT_EQ(wall.passes[i].name, r.framePasses()[i].name);
        EXPECT_GE(wall.passes[i].ms, 0.0);
        EXPECT_GE(gpuTime.ms(wall.passes[i].name), 0.0);
    }
    EXPECT_EQ(wall.ms("no such pass"), 0.0);
}
