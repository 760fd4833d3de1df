# The two set-up commands of the README:
#   make run    install Debian deps, build (release), run the main job on built-in defaults
#   make test   install Debian deps, build (release), run the whole test suite
# Other targets: deps, build, debug, asan, bench, install, clean.
#   make asan       AddressSanitizer + UBSan build of every module without libtorch, tests
#                   not labelled slow (build/asan)
#   make install    cmake --install build/release into PREFIX (default /usr/local)
# COUNTERSWARM_WERROR=ON (environment or make argument) turns warnings into errors; .ci/run
# sets it.
JOBS ?= $(shell nproc)
PREFIX ?= /usr/local
COUNTERSWARM_WERROR ?= OFF
CONFIGURE_FLAGS = -DCOUNTERSWARM_WERROR=$(COUNTERSWARM_WERROR)

.PHONY: deps build run test debug asan bench install clean
deps:
	scripts/install-deps

build: deps
	cmake --preset release $(CONFIGURE_FLAGS) >/dev/null
	cmake --build --preset release -j $(JOBS)

run: build
	scripts/main-job

test: build
	ctest --preset release -j $(JOBS)

debug: deps
	cmake --preset debug $(CONFIGURE_FLAGS) >/dev/null && cmake --build --preset debug -j $(JOBS)
	ctest --preset debug -j $(JOBS)

asan: deps
	cmake --preset asan $(CONFIGURE_FLAGS) >/dev/null && cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS) -LE slow

bench: build
	./build/release/counterswarm bench physics

install: build
	cmake --install build/release --prefix $(PREFIX)

clean:
	rm -rf build
