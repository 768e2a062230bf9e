"""The directory the Python package is installed in for a prefix (argv[1]):
Debian's own for /usr and /usr/local, both on its interpreter's sys.path;
PREFIX/lib/python3.X/site-packages for any other prefix (PYTHONPATH then
names it)."""
import sys
import sysconfig

prefix = sys.argv[1].rstrip("/") or "/"
if prefix == "/usr" and "deb_system" in sysconfig.get_scheme_names():
    print(sysconfig.get_path("purelib", "deb_system", vars={"base": "/usr"}))
elif prefix == "/usr/local" and "posix_local" in sysconfig.get_scheme_names():
    print(sysconfig.get_path("purelib", "posix_local", vars={"base": "/usr"}))
else:
    print(sysconfig.get_path("purelib", "posix_prefix",
                             vars={"base": prefix, "platbase": prefix}))
