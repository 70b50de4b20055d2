# The two commands a newcomer needs (both install what they need first; safe to re-run):
#   make demo   run the main scenario (Follow the Leader) in the simulator
#   make test   run every test: pytest suites under tests/ and every package's rostests
# Extra arguments for the test runner: make test ARGS="-k line_follow"
.PHONY: setup demo test bench clean

setup:
	@tools/setup.sh

demo: setup
	@tools/demo.sh $(ARGS)

test: setup
	@tools/run_tests.sh $(ARGS)

bench: setup
	@tools/run_benchmarks.sh $(ARGS)

clean:
	rm -rf build devel .stamps artifacts .ros_home
