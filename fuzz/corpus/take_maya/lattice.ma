//Maya ASCII 2017 scene
//Name: seed.ma
requires maya "2017";
currentUnit -l centimeter -a degree -t film;
createNode transform -s -n "persp";
	setAttr ".t" -type "double3" 9 76 40 ;
createNode camera -s -n "perspShape" -p "persp";
createNode transform -n "MoCap";
createNode transform -n "v9" -p "MoCap";
createNode transform -n "v11" -p "MoCap";
createNode transform -n "v13" -p "MoCap";
createNode transform -n "v15" -p "MoCap";
createNode transform -n "v25" -p "MoCap";
createNode transform -n "v27" -p "MoCap";
createNode transform -n "v29" -p "MoCap";
createNode transform -n "v31" -p "MoCap";
createNode animCurveTL -n "v9_translateX";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 -2.5 4.4000000000000004 -2.5
		 4.8000000000000007 -2.5 5.2000000000000002 -2.5;
createNode animCurveTL -n "v9_translateY";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 -2.5 4.4000000000000004 -2.6000000000000001
		 4.8000000000000007 -2.7000000000000002 5.2000000000000002 -2.7999999999999998;
createNode animCurveTL -n "v9_translateZ";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 1.375 4.4000000000000004 1.375
		 4.8000000000000007 1.375 5.2000000000000002 1.375;
createNode animCurveTL -n "v11_translateX";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 -0.5 4.4000000000000004 -0.45792645075960514
		 4.8000000000000007 -0.41585290151921034 5.2000000000000002 -0.37377935227881554;
createNode animCurveTL -n "v11_translateY";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 -2.5 4.4000000000000004 -2.5
		 4.8000000000000007 -2.5 5.2000000000000002 -2.5;
createNode animCurveTL -n "v11_translateZ";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 1.675 4.4000000000000004 1.675
		 4.8000000000000007 1.675 5.2000000000000002 1.675;
createNode animCurveTL -n "v13_translateX";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 1.5 4.4000000000000004 1.5454648713412842
		 4.8000000000000007 1.5909297426825681 5.2000000000000002 1.6363946140238523;
createNode animCurveTL -n "v13_translateY";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 -2.5 4.4000000000000004 -2.5
		 4.8000000000000007 -2.5 5.2000000000000002 -2.5;
createNode animCurveTL -n "v13_translateZ";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 1.575 4.4000000000000004 1.575
		 4.8000000000000007 1.575 5.2000000000000002 1.575;
createNode animCurveTL -n "v15_translateX";
	setAttr ".tan" 18;
	setAttr -s 3 ".ktv";
	setAttr ".ktv[0:2]" 
		 4 3.5 4.4000000000000004 3.5070560004029931
		 5.2000000000000002 3.5211680012089799;
createNode animCurveTL -n "v15_translateY";
	setAttr ".tan" 18;
	setAttr -s 3 ".ktv";
	setAttr ".ktv[0:2]" 
		 4 -2.5 4.4000000000000004 -2.6000000000000001
		 5.2000000000000002 -2.7999999999999998;
createNode animCurveTL -n "v15_translateZ";
	setAttr ".tan" 18;
	setAttr -s 3 ".ktv";
	setAttr ".ktv[0:2]" 
		 4 1.075 4.4000000000000004 1.075
		 5.2000000000000002 1.075;
createNode animCurveTL -n "v25_translateX";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 -2.5 4.4000000000000004 -2.5378401247653963
		 4.8000000000000007 -2.5756802495307927 5.2000000000000002 -2.6135203742961894;
createNode animCurveTL -n "v25_translateY";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 -0.5 4.4000000000000004 -0.5
		 4.8000000000000007 -0.5 5.2000000000000002 -0.5;
createNode animCurveTL -n "v25_translateZ";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 1.675 4.4000000000000004 1.675
		 4.8000000000000007 1.675 5.2000000000000002 1.675;
createNode animCurveTL -n "v27_translateX";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 -0.5 4.4000000000000004 -0.54794621373315688
		 4.8000000000000007 -0.59589242746631388 5.2000000000000002 -0.64383864119947076;
createNode animCurveTL -n "v27_translateY";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 -0.5 4.4000000000000004 -0.5
		 4.8000000000000007 -0.5 5.2000000000000002 -0.5;
createNode animCurveTL -n "v27_translateZ";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 1.9750000000000001 4.4000000000000004 1.9750000000000001
		 4.8000000000000007 1.9750000000000001 5.2000000000000002 1.9750000000000001;
createNode animCurveTL -n "v29_translateX";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 1.5 4.4000000000000004 1.4860292250900538
		 4.8000000000000007 1.4720584501801075 5.2000000000000002 1.458087675270161;
createNode animCurveTL -n "v29_translateY";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 -0.5 4.4000000000000004 -0.59999999999999998
		 4.8000000000000007 -0.69999999999999996 5.2000000000000002 -0.80000000000000004;
createNode animCurveTL -n "v29_translateZ";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 1.875 4.4000000000000004 1.875
		 4.8000000000000007 1.875 5.2000000000000002 1.875;
createNode animCurveTL -n "v31_translateX";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 3.5 4.4000000000000004 3.5328493299359396
		 4.8000000000000007 3.5656986598718787 5.2000000000000002 3.5985479898078183;
createNode animCurveTL -n "v31_translateY";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 -0.5 4.4000000000000004 -0.5
		 4.8000000000000007 -0.5 5.2000000000000002 -0.5;
createNode animCurveTL -n "v31_translateZ";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]" 
		 4 1.375 4.4000000000000004 1.375
		 4.8000000000000007 1.375 5.2000000000000002 1.375;
connectAttr "v9_translateX.o" "v9.tx";
connectAttr "v9_translateY.o" "v9.ty";
connectAttr "v9_translateZ.o" "v9.tz";
connectAttr "v11_translateX.o" "v11.tx";
connectAttr "v11_translateY.o" "v11.ty";
connectAttr "v11_translateZ.o" "v11.tz";
connectAttr "v13_translateX.o" "v13.tx";
connectAttr "v13_translateY.o" "v13.ty";
connectAttr "v13_translateZ.o" "v13.tz";
connectAttr "v15_translateX.o" "v15.tx";
connectAttr "v15_translateY.o" "v15.ty";
connectAttr "v15_translateZ.o" "v15.tz";
connectAttr "v25_translateX.o" "v25.tx";
connectAttr "v25_translateY.o" "v25.ty";
connectAttr "v25_translateZ.o" "v25.tz";
connectAttr "v27_translateX.o" "v27.tx";
connectAttr "v27_translateY.o" "v27.ty";
connectAttr "v27_translateZ.o" "v27.tz";
connectAttr "v29_translateX.o" "v29.tx";
connectAttr "v29_translateY.o" "v29.ty";
connectAttr "v29_translateZ.o" "v29.tz";
connectAttr "v31_translateX.o" "v31.tx";
connectAttr "v31_translateY.o" "v31.ty";
connectAttr "v31_translateZ.o" "v31.tz";
// End of seed.ma
