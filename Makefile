# The two set-up commands of the README:
#   make run    install Debian deps, build (release), run the main job on built-in defaults
#   make test   install Debian deps, build (release), run the whole test suite
# Other targets: deps, build, debug, asan, bench, clean.
JOBS ?= $(shell nproc)

.PHONY: deps build run test debug asan bench clean
deps:
	scripts/install-deps

build: deps
	cmake --preset release >/dev/null
	cmake --build --preset release -j $(JOBS)

run: build
	scripts/main-job

test: build
	ctest --preset release -j $(JOBS)

debug: deps
	cmake --preset debug >/dev/null && cmake --build --preset debug -j $(JOBS)
	ctest --preset debug -j $(JOBS)

asan: deps
	cmake --preset asan >/dev/null && cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS) -LE slow

bench: build
	./build/release/counterswarm bench physics

clean:
	rm -rf build
