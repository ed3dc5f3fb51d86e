"""wheelmaint._lazy: a package's names imported on first use (PEP 562)."""

import sys

import pytest

from wheelmaint._lazy import lazy_attributes


def test_a_lazy_name_is_imported_from_its_module_on_first_use():
    getattr_ = lazy_attributes("wheelmaint.fake", "wheelmaint", {"ms_to_kmh": ".units"})
    from wheelmaint.units import ms_to_kmh

    assert getattr_("ms_to_kmh") is ms_to_kmh


def test_a_name_not_in_the_table_is_an_attribute_error_naming_the_module():
    getattr_ = lazy_attributes("wheelmaint.fake", "wheelmaint", {"ms_to_kmh": ".units"})
    with pytest.raises(AttributeError, match=r"^module 'wheelmaint\.fake' has no attribute 'kmh'$"):
        getattr_("kmh")


def test_the_laws_package_resolves_its_names_lazily():
    import wheelmaint.laws as laws

    assert laws.lugre_force is sys.modules["wheelmaint.laws.friction"].lugre_force
    with pytest.raises(AttributeError, match="wheelmaint.laws"):
        laws.no_such_law  # noqa: B018
