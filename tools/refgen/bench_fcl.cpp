// FCL (C++, Debian's libfcl-dev 0.7) mesh–mesh collision and distance on the benchmark cases,
// without Python's call overhead. Bench only, never built in CI.
// Build: g++ -O2 -std=c++17 tools/refgen/bench_fcl.cpp $(pkg-config --cflags --libs fcl) -o /tmp/bench_fcl
// Run:   ~/.cache/fcl-venv/bin/python tools/refgen/fcl_cases.py > /tmp/fcl_cases.txt
//        taskset -c 0 /tmp/bench_fcl /tmp/fcl_cases.txt
// Models are BVHModel<OBBRSS> (python-fcl's default), as in tools/refgen/bench_fcl.py. Time per
// call: minimum over 150 batches of ~1 ms (wall clock), the method of the Rust side
// (crates/armkit-collision/tests/cpu_time.rs).
#include <fcl/fcl.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

using Model = fcl::BVHModel<fcl::OBBRSSd>;

static std::shared_ptr<Model> read_mesh(std::istream& in) {
  size_t nv, nt;
  in >> nv >> nt;
  std::vector<fcl::Vector3d> v(nv);
  std::vector<fcl::Triangle> t(nt);
  for (auto& p : v) in >> p[0] >> p[1] >> p[2];
  for (auto& f : t) {
    size_t a, b, c;
    in >> a >> b >> c;
    f = fcl::Triangle(a, b, c);
  }
  auto m = std::make_shared<Model>();
  m->beginModel();
  m->addSubModel(v, t);
  m->endModel();
  return m;
}

static fcl::Transform3d read_pose(std::istream& in) {
  double x[16];
  for (double& e : x) in >> e;
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  fcl::Matrix3d r;
  r << x[0], x[1], x[2], x[4], x[5], x[6], x[8], x[9], x[10];
  tf.linear() = r;
  tf.translation() = fcl::Vector3d(x[3], x[7], x[11]);
  return tf;
}

template <class F>
static double min_batch_us(F f) {
  using clk = std::chrono::steady_clock;
  auto t0 = clk::now();
  f();
  double one = std::chrono::duration<double>(clk::now() - t0).count();
  long n = std::max(1L, long(1e-3 / std::max(one, 1e-9)));
  double best = 1e30;
  for (int b = 0; b < 150; ++b) {
    auto s = clk::now();
    for (long i = 0; i < n; ++i) f();
    best = std::min(best, std::chrono::duration<double>(clk::now() - s).count() / n);
  }
  return best * 1e6;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: bench_fcl CASES.txt\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  std::string name;
  std::printf("{\n");
  bool first = true;
  while (in >> name) {
    auto a = read_mesh(in);
    auto b = read_mesh(in);
    fcl::Transform3d ta = read_pose(in), tb = read_pose(in);
    fcl::CollisionObjectd oa(a, ta), ob(b, tb);
    bool hit = false;
    double dist = 0;
    double c_us = min_batch_us([&] {
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      fcl::collide(&oa, &ob, req, res);
      hit = res.isCollision();
    });
    double d_us = min_batch_us([&] {
      fcl::DistanceRequestd req;
      fcl::DistanceResultd res;
      fcl::distance(&oa, &ob, req, res);
      dist = res.min_distance;
    });
    std::printf("%s \"%s\": {\"collision_us\": %.4f, \"distance_us\": %.4f, \"collision\": %s, \"distance\": %.9f}",
                first ? "" : ",\n", name.c_str(), c_us, d_us, hit ? "true" : "false", dist);
    first = false;
    std::fflush(stdout);
  }
  std::printf("\n}\n");
  return 0;
}
