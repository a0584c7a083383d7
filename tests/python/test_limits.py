"""Memory and work limits: a request estimated above them is refused
before any work, naming the key that drives its cost."""

import pytest

import aeroplate


def test_defaults_and_set_limits():
    aeroplate.set_limits(reset=True)
    d = aeroplate.limits()
    assert d["max_memory"] == 4 << 30
    assert d["max_work"] == 1e12
    aeroplate.set_limits(max_memory="8GiB", max_work=5e12)
    assert aeroplate.limits() == {"max_memory": 8 << 30, "max_work": 5e12}
    aeroplate.set_limits(reset=True)


def test_bad_limits_name_their_key():
    for bad in ["4 parsecs", "-1", "0"]:
        with pytest.raises(aeroplate.ConfigError) as e:
            aeroplate.set_limits(max_memory=bad)
        assert e.value.key == "max_memory"
    with pytest.raises(aeroplate.ConfigError) as e:
        aeroplate.set_limits(max_work="x")
    assert e.value.key == "max_work"


def test_a_costly_model_is_refused_naming_the_key():
    aeroplate.set_limits(reset=True)
    with pytest.raises(aeroplate.ConfigError) as e:
        aeroplate.Model().with_(**{"discretization.degree": 10, "discretization.spans": 165})
    assert e.value.key == "discretization.spans"
    assert "max_memory" in e.value.reason
    aeroplate.set_limits(max_memory=1)
    try:
        with pytest.raises(aeroplate.ConfigError) as e:
            aeroplate.Model()
        assert "needs an estimated" in e.value.reason
    finally:
        aeroplate.set_limits(reset=True)
