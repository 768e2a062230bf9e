build-clang/src/core/dense.o: src/core/dense.c src/core/dense_impl.h

src/core/dense_impl.h:
