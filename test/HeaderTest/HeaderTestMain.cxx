// The header test's program: it passes when every generated translation unit compiled.
int
main()
{
  return 0;
}
